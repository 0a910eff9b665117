// mmprint plot: the image is written at the size asked, with the paths and the curves where
// they belong; bad input gets one message naming the place, and leaves no file behind.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "mmprint/core/atomic_file.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/host/plot.hpp"
#include "mmprint/plot/canvas.hpp"
#include "mmprint/plot/kit.hpp"
#include "mmprint/plot/plot.hpp"
#include "testing.hpp"

namespace fs = std::filesystem;
using mmprint::plot::run_plot;
using mmprint::testing::read_file;

namespace {

// A directory of this process' own, removed when the tests end.
fs::path temp(const std::string& name) {
  static const struct Dir {
    fs::path path = fs::temp_directory_path() / ("mmprint_plot_" + std::to_string(::getpid()));
    Dir() { fs::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } dir;
  return dir.path / name;
}

const char* const kHeader =
    "t,line,x_d,y_d,z_d,x,y,z,x_q,y_q,theta_q,rot_q,z_q,r_q,v,omega,rot_dot,z_dot,r_dot,"
    "beta_left,beta_right,beta_rot,beta_z,beta_r,e";

// A synthetic trajectory at 100 Hz: the platform drives along +x (or stands still), the nozzle
// circles 50 mm around a point 0.3 m ahead of it, one lap in 4 s, printing three quarters of
// each lap and travelling the last. r_dot swings to ±0.1 m/s, beyond the default ±0.02.
// An extra text column at the end must be skipped.
std::string synthetic_csv(int rows, bool platform_moves = true) {
  std::string s = std::string(kHeader) + ",note\n";
  double e = 0;
  for (int i = 0; i < rows; ++i) {
    const double t = 0.01 * i;
    const double xq = platform_moves ? 0.1 * t : 0.0, yq = 0, theta = 0.2 * std::sin(t);
    const double lap = t / 4 - std::floor(t / 4), a = 2 * std::numbers::pi * lap;
    const double x = xq + 0.3 + 0.05 * std::cos(a), y = yq + 0.05 * std::sin(a), z = 0.2;
    if (i > 0 && lap < 0.75) e += 0.004;
    s += fmt::format(
        "{:.6f},{},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},"
        "{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},128,128,128,128,128,{:.6f},ok\n",
        t, 1 + i / 100, x, y, z, x, y, z, xq, yq, theta, 0.5 * std::sin(t), 0.01 + 0.001 * t,
        0.2 + 0.05 * std::sin(2 * t), platform_moves ? 0.1 : 0.0, 0.2 * std::cos(t),
        0.5 * std::cos(t), 0.001, 0.1 * std::cos(2 * t), e);
  }
  return s;
}

fs::path write_csv(const std::string& name, const std::string& text) {
  const fs::path p = temp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

struct Result {
  int code = -1;
  std::string out, err;
};

Result plot(const fs::path& csv, const fs::path& output, int width = 1000, int height = 750,
            const fs::path& truth = {}) {
  mmprint::plot::Options o;
  o.csv = csv.string();
  o.truth = truth.string();
  o.output = output.string();
  o.width = width;
  o.height = height;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  Result r;
  r.code = run_plot(o);
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

// Files next to `output` whose name starts with its name: the output or a temporary of it.
std::vector<std::string> traces_of(const fs::path& output) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(output.parent_path()))
    if (entry.path().filename().string().starts_with(output.filename().string()))
      found.push_back(entry.path().filename().string());
  return found;
}

// The ink of one of the figure's colours in the columns [x0, x1) [px²]. A pixel of that colour
// blended with the white under it by α (anti-aliasing, a thin line's edges) counts α, so a
// line of length l and width w has about l·w, wherever it falls on the pixel grid. Pixels of
// other colours (and this one blended with them, where lines cross) do not count.
struct Rgb {
  int r, g, b;
};
double ink(const cv::Mat& bgr, int x0, int x1, Rgb colour) {
  const double cr = 255 - colour.r, cg = 255 - colour.g, cb = 255 - colour.b;
  const double full = cr * cr + cg * cg + cb * cb;
  double area = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = x0; x < x1; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const double dr = 255 - p[2], dg = 255 - p[1], db = 255 - p[0];
      const double alpha = (dr * cr + dg * cg + db * cb) / full;
      if (alpha < 0.25) continue;
      // The distance from the blend α·colour: 8-bit rounding is a few units.
      const double er = dr - alpha * cr, eg = dg - alpha * cg, eb = db - alpha * cb;
      if (er * er + eg * eg + eb * eb > 6.0 * 6.0) continue;
      area += std::min(alpha, 1.0);
    }
  return area;
}

// The figures' colours (trajectory_figure.cpp, print_figure.cpp).
constexpr Rgb kPrinting{31, 78, 156}, kTravel{242, 142, 43}, kPlatform{123, 50, 148},
    kCurve{31, 119, 180}, kLimit{214, 39, 40}, kTrue{230, 110, 20};

// A canvas of the test's own, drawn by `draw` and written to `path`.
template <class Draw>
void draw_to(const fs::path& path, mmprint::plot::Format format, int width, int height, Draw draw) {
  mmprint::AtomicFile out(path.string());
  mmprint::plot::Canvas canvas(format, width, height, out);
  draw(canvas);
  canvas.finish();
}

cv::Mat read_png(const fs::path& png) {
  const std::string bytes = read_file(png.string());
  return cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
}

// The smallest box [x0, x1) × [y0, y1) holding every pixel of `rows` darker than mid-grey.
struct InkBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0; }
  int w() const { return x1 - x0; }
  int h() const { return y1 - y0; }
};
InkBox ink_box(const cv::Mat& bgr, int row0, int row1) {
  InkBox b;
  for (int y = row0; y < row1; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (p[0] + p[1] + p[2] >= 3 * 128) continue;
      b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y);
      b.x1 = std::max(b.x1, x + 1), b.y1 = std::max(b.y1, y + 1);
    }
  return b;
}

// The tags of an SVG nest properly: every element opened is closed, in order.
bool tags_balanced(const std::string& svg) {
  std::vector<std::string> open;
  for (std::size_t i = svg.find('<'); i != std::string::npos; i = svg.find('<', i + 1)) {
    const std::size_t end = svg.find('>', i);
    if (end == std::string::npos) return false;
    const std::string tag = svg.substr(i + 1, end - i - 1);
    if (tag.empty()) return false;
    if (tag.back() == '/' || tag[0] == '?' || tag[0] == '!') continue;  // self-closing, <?xml ?>
    const std::string name =
        tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" /", 1) - (tag[0] == '/' ? 1 : 0));
    if (tag[0] != '/') {
      open.push_back(name);
    } else {
      if (open.empty() || open.back() != name) return false;
      open.pop_back();
    }
  }
  return open.empty();
}

// The glyphs cairo set the text with: each <use> of a <symbol> "glyphF-G" is one character,
// G = 0 the font's .notdef (the box of a character it does not have).
struct Glyphs {
  std::vector<std::string> uses;  // the symbols' ids, in order
  bool all_defined = true;
  std::size_t missing = 0;
};
Glyphs glyphs_of(const std::string& svg) {
  Glyphs g;
  const std::string use = "<use xlink:href=\"#";
  for (std::size_t i = svg.find(use); i != std::string::npos; i = svg.find(use, i + 1)) {
    const std::size_t at = i + use.size();
    const std::string id = svg.substr(at, svg.find('"', at) - at);
    g.uses.push_back(id);
    g.all_defined = g.all_defined &&
                    svg.find("<symbol overflow=\"visible\" id=\"" + id + "\"") != std::string::npos;
    g.missing += id.ends_with("-0");
  }
  return g;
}

// A print's log and its truth log at 100 Hz with known errors: the platform drives along x
// while its heading swings through ±π (the wrap must not count as an error); the measured
// pose is 1 mm ahead of the true one in x, the true one 2 mm ahead of the plan, and the true
// heading 0.01 rad past the plan; the true joints are off by 0.5 mm (z, r) and 0.02 rad.
struct PrintLogs {
  std::string log, truth;
};
PrintLogs print_logs(int rows) {
  PrintLogs p;
  p.log =
      "t,line,x_q,y_q,theta_q,rot_q,z_q,r_q,x_qd,y_qd,theta_qd,rot_qd,z_qd,r_qd,v,omega,"
      "rot_dot,z_dot,r_dot,beta_left,beta_right,beta_rot,beta_z,beta_r,battery\n";
  p.truth = "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e\n";
  const auto wrap = [](double a) { return std::remainder(a, 2 * std::numbers::pi); };
  for (int i = 0; i < rows; ++i) {
    const double t = 0.01 * (i + 1);
    const double x = 0.01 * t, y = 0.002 * std::sin(t), th = wrap(3.0 + 0.1 * t);
    const double rot = 0.3 * std::sin(t), z = 0.05, r = 0.175 + 0.01 * std::cos(t);
    const double tx = x + 0.002, tth = wrap(th + 0.01);
    p.log += fmt::format(
        "{:.2f},{},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},"
        "{:.9f},0,0,0,0,0,128,128,128,129,128,12.6\n",
        t, 1 + i / 100, tx + 0.001, y, tth, rot + 0.02, z + 0.0005, r - 0.0005, x, y, th, rot, z,
        r);
    p.truth += fmt::format("{:.2f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},0,0,0,0\n", t, tx, y,
                           tth, rot + 0.02, z + 0.0005, r - 0.0005);
  }
  return p;
}

}  // namespace

TEST(Plot, PrintLogFigureShowsTheKnownErrors) {
  const PrintLogs logs = print_logs(3000);
  const fs::path log = write_csv("run_log.csv", logs.log);
  const fs::path truth = write_csv("run_truth.csv", logs.truth);
  const fs::path png = temp("run.png");
  const Result r = plot(log, png, 1600, 1200, truth);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 000 periods"), std::string::npos) << r.out;
  // The errors as constructed (0.01 rad = 0.573 deg; the heading's wrap is no error).
  for (const char* line : {"z_q      true - desired      rms  0.500, max |e|  0.500 mm",
                           "r_q      true - desired      rms  0.500, max |e|  0.500 mm",
                           "rot_q    true - desired      rms   1.15, max |e|   1.15 deg",
                           "x_q      true - desired      rms   2.00, max |e|   2.00 mm",
                           "x_q      measured - true     rms   1.00, max |e|   1.00 mm",
                           "y_q      true - desired      rms      0, max |e|      0 mm",
                           "theta_q  true - desired      rms  0.573, max |e|  0.573 deg",
                           "theta_q  measured - true     rms      0, max |e|      0 deg"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  const std::string bytes = read_file(png.string());
  const cv::Mat image =
      cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1600);
  // Five of the eight panels show a true curve apart from the others (figures 7-10 and 14; in
  // 11-13 the measured one lies over it), four a measured one (9, 10, 12, 14): each ~700 px
  // long and 1.3 px wide. At least half of that ink, well above what one legend sample has.
  EXPECT_GT(ink(image, 0, image.cols, kTrue), 0.5 * 5 * 700 * 1.3) << "the true curves";
  EXPECT_GT(ink(image, 0, image.cols, kCurve), 0.5 * 4 * 700 * 1.3) << "the measured curves";

  // Without the truth, the errors are measured against desired, as on a real robot.
  const Result alone = plot(log, temp("run_alone.svg"));
  ASSERT_EQ(alone.code, 0) << alone.err;
  EXPECT_NE(alone.out.find("x_q      measured - desired  rms   3.00, max |e|   3.00 mm"),
            std::string::npos)
      << alone.out;
  EXPECT_EQ(alone.out.find("measured - true"), std::string::npos) << alone.out;
}

TEST(Plot, PrintLogsOfDifferentRunsAreRefused) {
  const PrintLogs logs = print_logs(50);
  const fs::path log = write_csv("mis_log.csv", logs.log);
  // A truth log whose 6th row is another period.
  std::string other = logs.truth;
  const std::size_t at = other.find("\n0.06,");
  ASSERT_NE(at, std::string::npos);
  other.replace(at, 6, "\n0.07,");
  const fs::path png = temp("mis.png");
  Result r = plot(log, png, 1000, 750, write_csv("mis_truth.csv", other));
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find("mis_truth.csv:7: error: t = 0.07 s where"), std::string::npos) << r.err;
  EXPECT_TRUE(traces_of(png).empty());
  // One cut short.
  const std::string cut = logs.truth.substr(0, logs.truth.find("\n0.31,") + 1);
  r = plot(log, png, 1000, 750, write_csv("short_truth.csv", cut));
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find("short_truth.csv:31: error: ends here, while"), std::string::npos) << r.err;
  EXPECT_TRUE(traces_of(png).empty());
  // A truth log beside a dry-run's CSV.
  r = plot(write_csv("traj.csv", synthetic_csv(10)), png, 1000, 750,
           write_csv("any_truth.csv", logs.truth));
  EXPECT_EQ(r.code, mmprint::kExitUsage);
  EXPECT_NE(r.err.find("--truth goes with a print's log"), std::string::npos) << r.err;
}

TEST(Plot, PngHasTheSizeAskedAndTheCurvesWhereTheyBelong) {
  const fs::path csv = write_csv("circle.csv", synthetic_csv(2000));
  const fs::path png = temp("circle.png");
  const Result r = plot(csv, png);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 000 rows"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("r_dot"), std::string::npos) << "r_dot exceeds its limit: " << r.out;
  EXPECT_EQ(r.out.find("rot_q ("), std::string::npos) << r.out;

  const std::string bytes = read_file(png.string());
  const cv::Mat image =
      cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1000);
  EXPECT_EQ(image.rows, 750);
  // The top view is the left half: the printing path, the travel, the platform path.
  const int half = image.cols * 55 / 100;
  // Each at least half the ink its geometry gives. At this size the layout's scale is 0.625: the
  // paths are 1.25 px wide (travel 0.625), the curves 0.81, the limit lines 0.94. The scene
  // is 2.35 m across ~490 px, ~190 px/m: the platform drives 2 m, the nozzle prints three
  // quarters of about as much and travels the rest.
  constexpr double kPxPerM = 190;
  EXPECT_GT(ink(image, 0, half, kPrinting), 0.5 * 1.5 * kPxPerM * 1.25) << "printing path";
  EXPECT_GT(ink(image, 0, half, kTravel), 0.5 * 0.5 * kPxPerM * 0.625) << "travel path";
  EXPECT_GT(ink(image, 0, half, kPlatform), 0.5 * 2.0 * kPxPerM * 1.25) << "platform path";
  // The time series are the right half: eight curves and sixteen dashed limit lines (6 px on,
  // 4 off), each ~400 px long. Nothing of the top view's colours there.
  EXPECT_GT(ink(image, half, image.cols, kCurve), 0.5 * 8 * 400 * 0.81) << "curves";
  EXPECT_GT(ink(image, half, image.cols, kLimit), 0.5 * 16 * 400 * 0.6 * 0.94) << "limit lines";
  EXPECT_LT(ink(image, half, image.cols, kPrinting) + ink(image, half, image.cols, kPlatform), 10);
  EXPECT_EQ(traces_of(png), std::vector<std::string>{"circle.png"});
}

TEST(Plot, SvgIsWellFormedWithPathsAndGlyphs) {
  const fs::path csv = write_csv("svg.csv", synthetic_csv(2000));
  const fs::path svg = temp("circle.svg");
  const Result r = plot(csv, svg, 1600, 1200);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = read_file(svg.string());
  EXPECT_TRUE(text.starts_with("<?xml")) << text.substr(0, 80);
  EXPECT_TRUE(text.ends_with("</svg>\n"));
  EXPECT_NE(text.find("width=\"1600px\" height=\"1200px\" viewBox=\"0 0 1600 1200\""),
            std::string::npos)
      << text.substr(0, 300);
  EXPECT_TRUE(tags_balanced(text));
  // The curves in their colour (cairo writes it in per cent), the text as the font's glyphs.
  EXPECT_NE(text.find("stroke:rgb(12.156863%,46.666667%,70.588235%)"), std::string::npos);
  const Glyphs glyphs = glyphs_of(text);
  EXPECT_GT(glyphs.uses.size(), 500u);
  EXPECT_TRUE(glyphs.all_defined) << "every <use> names a <symbol>";
  EXPECT_EQ(glyphs.missing, 0u) << "characters the font does not have";
  // A regression bound, a third above the 520 kB it is: what the figure draws shows in its size
  // (SvgDoesNotGrowWithARetracedPath says it does not grow with the rows).
  EXPECT_LT(text.size(), 700'000u);
}

TEST(Plot, SvgDoesNotGrowWithARetracedPath) {
  // The platform stands still and the nozzle goes round the same circle: ten times the laps
  // must not make a file anywhere near ten times as large.
  const fs::path few = write_csv("few.csv", synthetic_csv(2000, false));
  const fs::path many = write_csv("many.csv", synthetic_csv(20000, false));
  const fs::path a = temp("few.svg"), b = temp("many.svg");
  ASSERT_EQ(plot(few, a).code, 0);
  ASSERT_EQ(plot(many, b).code, 0);
  EXPECT_LT(fs::file_size(b), fs::file_size(a) * 3 / 2) << fs::file_size(a);
}

TEST(Plot, MissingColumnIsNamed) {
  std::string text = synthetic_csv(10);
  text.replace(text.find("theta_q"), 7, "heading");
  const fs::path csv = write_csv("nocol.csv", text);
  const fs::path png = temp("nocol.png");
  const Result r = plot(csv, png);
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find(csv.string() + ":1: error: missing column 'theta_q'"), std::string::npos)
      << r.err;
  EXPECT_TRUE(traces_of(png).empty());
}

TEST(Plot, BadNumberNamesTheLineAndColumn) {
  std::string text = synthetic_csv(10);
  // Line 5 is the fourth data row; its 7th field is y.
  std::size_t at = 0;
  for (int i = 0; i < 4; ++i) at = text.find('\n', at) + 1;
  std::size_t field = at;
  for (int i = 0; i < 6; ++i) field = text.find(',', field) + 1;
  text.replace(field, text.find(',', field) - field, "1.2.3");
  const fs::path csv = write_csv("badnum.csv", text);
  const fs::path svg = temp("badnum.svg");
  const Result r = plot(csv, svg);
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find(fmt::format("{}:5:{}: error: column 'y': '1.2.3' is not a number",
                                   csv.string(), field - at + 1)),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(traces_of(svg).empty());
}

TEST(Plot, FailureKeepsTheOldImage) {
  const fs::path png = temp("kept.png");
  std::ofstream(png) << "old";
  std::string text = synthetic_csv(10);
  text.resize(text.size() - 20);  // cut off in the middle of the last row
  const Result r = plot(write_csv("cut.csv", text), png);
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find("cut.csv:11: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fields where the header has 26"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(png.string()), "old");
  EXPECT_EQ(traces_of(png), std::vector<std::string>{"kept.png"});
}

TEST(Plot, EmptyInputs) {
  const fs::path png = temp("empty.png");
  Result r = plot(write_csv("empty.csv", ""), png);
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find("empty.csv: error: empty file"), std::string::npos) << r.err;
  r = plot(write_csv("header.csv", std::string(kHeader) + "\n\n"), png);
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find("header.csv: error: no data rows"), std::string::npos) << r.err;
  r = plot(temp("no_such.csv"), png);
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find("no_such.csv: error: cannot open"), std::string::npos) << r.err;
  EXPECT_TRUE(traces_of(png).empty());
}

TEST(Plot, BadOutputs) {
  const fs::path csv = write_csv("ok.csv", synthetic_csv(10));
  Result r = plot(csv, temp("out.jpg"));
  EXPECT_EQ(r.code, mmprint::kExitUsage);
  EXPECT_NE(r.err.find("out.jpg: error: unknown image format"), std::string::npos) << r.err;
  EXPECT_EQ(plot(csv, temp("out")).code, mmprint::kExitUsage);
  EXPECT_EQ(plot(csv, temp("PLOT.PNG")).code, 0) << "the extension is case-insensitive";
  r = plot(csv, temp("no_such_dir") / "out.png");
  EXPECT_EQ(r.code, mmprint::kExitInput);
  EXPECT_NE(r.err.find("cannot create the output file"), std::string::npos) << r.err;
  EXPECT_EQ(plot(csv, temp("small.png"), 100, 100).code, mmprint::kExitUsage);
}

TEST(Plot, ParsesSizes) {
  int w = 1, h = 2;
  EXPECT_TRUE(mmprint::host::parse_plot_size("1920x1080", w, h));
  EXPECT_EQ(w, 1920);
  EXPECT_EQ(h, 1080);
  for (const char* bad : {"", "1920", "1920x", "x1080", "1920x1080px", "10x10", "99999x1000"})
    EXPECT_FALSE(mmprint::host::parse_plot_size(bad, w, h)) << bad;
  EXPECT_EQ(w, 1920);
}

TEST(Plot, FileNameNotInUtf8StillDrawsTheFigure) {
  // "café.csv" in Latin-1: the title holds a byte that is not UTF-8, which cairo would refuse
  // along with everything drawn after it.
  const fs::path csv = write_csv("caf\xe9.csv", synthetic_csv(500));
  const fs::path png = temp("latin1.png");
  const Result r = plot(csv, png);
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat image = read_png(png);
  ASSERT_FALSE(image.empty());
  EXPECT_GT(ink(image, image.cols * 55 / 100, image.cols, kCurve), 1000) << "the curves drawn";
}

TEST(PlotCanvas, TextWidthGrowsWithTheStringAndIsWhatIsDrawn) {
  using mmprint::plot::Align;
  const fs::path png = temp("text_width.png");
  constexpr double kSize = 40;  // [px] cap height
  double w = 0;
  draw_to(png, mmprint::plot::Format::png, 1000, 300, [&](mmprint::plot::Canvas& c) {
    const double one = c.text_width("1", kSize), ten = c.text_width("10", kSize);
    const double degrees = c.text_width("10°", kSize);
    EXPECT_GT(one, 0.3 * kSize);
    EXPECT_GT(ten, one + 0.3 * kSize);
    EXPECT_GT(degrees, ten + 0.2 * kSize) << "the degree sign takes room";
    EXPECT_GT(c.text_width("10°", kSize, true), degrees) << "bold is wider";
    EXPECT_NEAR(c.text_width("10°", 2 * kSize), 2 * degrees, 0.01 * degrees)
        << "unhinted: the width scales with the size";
    EXPECT_EQ(c.text_width("", kSize), 0);
    w = c.text_width("HHHH", kSize);
    c.text({100, 100}, "HHHH", kSize, {0, 0, 0}, Align::left);
    c.text({900, 200}, "HHHH", kSize, {0, 0, 0}, Align::right);
  });
  const cv::Mat image = read_png(png);
  ASSERT_FALSE(image.empty());
  // H's side bearings are a tenth of an em (~5 px here): its ink starts just after the text's
  // origin and ends just before its advance; the size is the capitals' height, on the baseline.
  const double bearing = 0.2 * kSize;
  const InkBox left = ink_box(image, 0, 150), right = ink_box(image, 150, 300);
  ASSERT_FALSE(left.empty());
  ASSERT_FALSE(right.empty());
  EXPECT_GE(left.x0, 100);
  EXPECT_LE(left.x0, 100 + bearing);
  EXPECT_LE(left.x1, 100 + w + 1);
  EXPECT_GE(left.x1, 100 + w - bearing);
  EXPECT_NEAR(left.h(), kSize, 1.5);
  EXPECT_NEAR(left.y1, 100, 1);
  EXPECT_LE(right.x1, 901);
  EXPECT_GE(right.x1, 900 - bearing);
  EXPECT_NEAR(right.w(), left.w(), 1);
}

TEST(PlotCanvas, DegreeSignIsARingAboveTheLine) {
  // Not the box of a character the font lacks (as tall as a capital, and down to the
  // descenders), nor U+FFFD, nor its UTF-8 read as two Latin-1 characters ("Â°", as wide
  // again): a small ring at the capitals' top.
  const fs::path png = temp("degree.png");
  constexpr double kSize = 100, kBaseline = 150;
  draw_to(png, mmprint::plot::Format::png, 300, 200, [&](mmprint::plot::Canvas& c) {
    c.text({50, kBaseline}, "°", kSize, {0, 0, 0}, mmprint::plot::Align::left);
  });
  const cv::Mat image = read_png(png);
  ASSERT_FALSE(image.empty());
  const InkBox ring = ink_box(image, 0, image.rows);
  ASSERT_FALSE(ring.empty());
  EXPECT_GT(ring.h(), 0.25 * kSize);
  EXPECT_LT(ring.h(), 0.5 * kSize);
  EXPECT_NEAR(ring.w(), ring.h(), 0.25 * ring.h());
  EXPECT_NEAR(ring.y0, kBaseline - kSize, 0.1 * kSize) << "at the capitals' top";
  const cv::Vec3b centre = image.at<cv::Vec3b>((ring.y0 + ring.y1) / 2, (ring.x0 + ring.x1) / 2);
  EXPECT_GT(centre[0] + centre[1] + centre[2], 3 * 200) << "hollow";
}

TEST(PlotCanvas, SvgTextIsTheFontsGlyphsBeyondAscii) {
  const fs::path svg = temp("glyphs.svg");
  draw_to(svg, mmprint::plot::Format::svg, 400, 100, [](mmprint::plot::Canvas& c) {
    c.text({10, 50}, "θ = 10°", 20, {0, 0, 0}, mmprint::plot::Align::left);
  });
  const std::string text = read_file(svg.string());
  EXPECT_TRUE(text.starts_with("<?xml")) << text.substr(0, 80);
  EXPECT_TRUE(tags_balanced(text));
  const Glyphs glyphs = glyphs_of(text);
  // θ, space, =, space, 1, 0, °: a glyph each, both spaces the same one, none missing.
  ASSERT_EQ(glyphs.uses.size(), 7u) << text;
  EXPECT_EQ(glyphs.uses[1], glyphs.uses[3]);
  EXPECT_EQ(std::set<std::string>(glyphs.uses.begin(), glyphs.uses.end()).size(), 6u);
  EXPECT_TRUE(glyphs.all_defined);
  EXPECT_EQ(glyphs.missing, 0u);
}

TEST(PlotCanvas, FitCutsWholeCharacters) {
  const fs::path png = temp("fit.png");
  draw_to(png, mmprint::plot::Format::png, 640, 480, [](mmprint::plot::Canvas& c) {
    std::string thetas;
    for (int i = 0; i < 40; ++i) thetas += "θ";
    const double room = c.text_width(thetas, 10) / 3;
    const std::string cut = mmprint::plot::fit(c, thetas, room, 10);
    EXPECT_LE(c.text_width(cut, 10), room);
    EXPECT_GT(c.text_width(cut, 10), room - 2 * c.text_width("θ", 10));
    ASSERT_TRUE(cut.ends_with("…")) << cut;
    const std::string kept = cut.substr(0, cut.size() - std::string("…").size());
    EXPECT_EQ(kept, thetas.substr(0, kept.size())) << "whole θs only";
    EXPECT_EQ(kept.size() % 2, 0u);
    EXPECT_EQ(mmprint::plot::fit(c, "short", room, 10), "short");
  });
}
