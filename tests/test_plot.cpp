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
#include <string>
#include <vector>

#include "mmprint/host/commands.hpp"
#include "mmprint/host/plot.hpp"
#include "testing.hpp"

namespace fs = std::filesystem;
using mmprint::host::PlotOptions;
using mmprint::host::run_plot;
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
  PlotOptions o;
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

// Pixels of a colour family in the columns [x0, x1): anti-aliasing blends a thin line with
// the white around it, so a family is a hue, not one exact colour.
enum class Hue { blue, orange, purple, red };
int count_hue(const cv::Mat& bgr, int x0, int x1, Hue hue) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = x0; x < x1; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const int b = p[0], g = p[1], r = p[2];
      bool match = false;
      switch (hue) {
        case Hue::blue:
          match = b > r + 70 && b > g + 35 && r < 110;
          break;
        case Hue::orange:
          match = r > 200 && g > 110 && g < 190 && b < 120;
          break;
        case Hue::purple:
          match = r > 90 && b > 110 && g + 40 < r && g + 40 < b;
          break;
        case Hue::red:
          match = r > 170 && g < 120 && b < 120;
          break;
      }
      n += match;
    }
  return n;
}

// The tags of an SVG nest properly: every element opened is closed, in order.
bool tags_balanced(const std::string& svg) {
  std::vector<std::string> open;
  for (std::size_t i = svg.find('<'); i != std::string::npos; i = svg.find('<', i + 1)) {
    const std::size_t end = svg.find('>', i);
    if (end == std::string::npos) return false;
    const std::string tag = svg.substr(i + 1, end - i - 1);
    if (tag.empty()) return false;
    if (tag.back() == '/') continue;  // self-closing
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

// A print's log and its truth log at 100 Hz with known errors: the platform drives along x
// while its heading swings through ±π (the wrap must not count as an error); the measured
// pose is 1 mm ahead of the true one in x, the true one 2 mm ahead of the plan, and the true
// heading 0.01 rad past the plan; the true joints are off by 0.5 mm (z, r) and 0.02 rad.
struct PrintLogs {
  std::string log, truth;
};
PrintLogs print_logs(int rows) {
  PrintLogs p;
  p.log = "t,line,x_q,y_q,theta_q,rot_q,z_q,r_q,x_qd,y_qd,theta_qd,rot_qd,z_qd,r_qd,v,omega,"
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
        t, 1 + i / 100, tx + 0.001, y, tth, rot + 0.02, z + 0.0005, r - 0.0005, x, y, th, rot, z, r);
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
  EXPECT_GT(count_hue(image, 0, image.cols, Hue::orange), 2000) << "the true curves";
  EXPECT_GT(count_hue(image, 0, image.cols, Hue::blue), 2000) << "the measured curves";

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
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
  EXPECT_NE(r.err.find("mis_truth.csv:7: error: t = 0.07 s where"), std::string::npos) << r.err;
  EXPECT_TRUE(traces_of(png).empty());
  // One cut short.
  const std::string cut = logs.truth.substr(0, logs.truth.find("\n0.31,") + 1);
  r = plot(log, png, 1000, 750, write_csv("short_truth.csv", cut));
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
  EXPECT_NE(r.err.find("short_truth.csv:31: error: ends here, while"), std::string::npos) << r.err;
  EXPECT_TRUE(traces_of(png).empty());
  // A truth log beside a dry-run's CSV.
  r = plot(write_csv("traj.csv", synthetic_csv(10)), png, 1000, 750,
           write_csv("any_truth.csv", logs.truth));
  EXPECT_EQ(r.code, mmprint::host::kExitUsage);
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
  EXPECT_GT(count_hue(image, 0, half, Hue::blue), 150) << "printing path";
  EXPECT_GT(count_hue(image, 0, half, Hue::orange), 30) << "travel path";
  EXPECT_GT(count_hue(image, 0, half, Hue::purple), 300) << "platform path";
  // The time series are the right half: the curves and the red limit lines.
  EXPECT_GT(count_hue(image, half, image.cols, Hue::blue), 2000) << "curves";
  EXPECT_GT(count_hue(image, half, image.cols, Hue::red), 2000) << "limit lines";
  EXPECT_EQ(traces_of(png), std::vector<std::string>{"circle.png"});
}

TEST(Plot, SvgIsWellFormedWithPolylines) {
  const fs::path csv = write_csv("svg.csv", synthetic_csv(2000));
  const fs::path svg = temp("circle.svg");
  const Result r = plot(csv, svg, 1600, 1200);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = read_file(svg.string());
  EXPECT_TRUE(text.starts_with("<svg")) << text.substr(0, 80);
  EXPECT_TRUE(text.ends_with("</svg>\n"));
  EXPECT_NE(text.find("width=\"1600\" height=\"1200\""), std::string::npos);
  EXPECT_NE(text.find("<polyline"), std::string::npos);
  EXPECT_NE(text.find(">rot_q [deg]</text>"), std::string::npos);
  EXPECT_TRUE(tags_balanced(text));
  EXPECT_LT(text.size(), 400'000u);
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
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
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
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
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
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
  EXPECT_NE(r.err.find("cut.csv:11: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fields where the header has 26"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(png.string()), "old");
  EXPECT_EQ(traces_of(png), std::vector<std::string>{"kept.png"});
}

TEST(Plot, EmptyInputs) {
  const fs::path png = temp("empty.png");
  Result r = plot(write_csv("empty.csv", ""), png);
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
  EXPECT_NE(r.err.find("empty.csv: error: empty file"), std::string::npos) << r.err;
  r = plot(write_csv("header.csv", std::string(kHeader) + "\n\n"), png);
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
  EXPECT_NE(r.err.find("header.csv: error: no data rows"), std::string::npos) << r.err;
  r = plot(temp("no_such.csv"), png);
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
  EXPECT_NE(r.err.find("no_such.csv: error: cannot open"), std::string::npos) << r.err;
  EXPECT_TRUE(traces_of(png).empty());
}

TEST(Plot, BadOutputs) {
  const fs::path csv = write_csv("ok.csv", synthetic_csv(10));
  Result r = plot(csv, temp("out.jpg"));
  EXPECT_EQ(r.code, mmprint::host::kExitUsage);
  EXPECT_NE(r.err.find("out.jpg: error: unknown image format"), std::string::npos) << r.err;
  EXPECT_EQ(plot(csv, temp("out")).code, mmprint::host::kExitUsage);
  EXPECT_EQ(plot(csv, temp("PLOT.PNG")).code, 0) << "the extension is case-insensitive";
  r = plot(csv, temp("no_such_dir") / "out.png");
  EXPECT_EQ(r.code, mmprint::host::kExitInput);
  EXPECT_NE(r.err.find("cannot create the output file"), std::string::npos) << r.err;
  EXPECT_EQ(plot(csv, temp("small.png"), 100, 100).code, mmprint::host::kExitUsage);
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
