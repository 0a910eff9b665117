#include "plot_canvas.hpp"

#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mmprint/core/error.hpp"
#include "mmprint/host/atomic_file.hpp"

namespace mmprint::host::plot {

std::optional<Format> format_of(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return std::nullopt;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "png") return Format::png;
  if (ext == "svg") return Format::svg;
  return std::nullopt;
}

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// The Hershey font is sized by a scale factor, not in pixels: the height of "X" at scale 1
// converts one to the other.
double cap_height_at_scale_1() {
  static const double h = [] {
    int baseline = 0;
    return static_cast<double>(cv::getTextSize("X", kFont, 1.0, 1, &baseline).height);
  }();
  return h;
}

double font_scale(double size) { return size / cap_height_at_scale_1(); }
// A thicker Hershey stroke fills small letters in; below 20 px bold is the text drawn twice,
// a pixel apart.
int font_thickness(double size, bool bold) { return bold && size >= 20 ? 2 : 1; }
bool doubled(double size, bool bold) { return bold && size < 20; }

double hershey_width(std::string_view s, double size, bool bold) {
  int baseline = 0;
  return cv::getTextSize(std::string(s), kFont, font_scale(size), font_thickness(size, bold),
                         &baseline)
             .width +
         (doubled(size, bold) ? 1.0 : 0.0);
}

// ------------------------------------------------------------------------------------- PNG

// PNG written with libpng's simplified API rather than OpenCV's imgcodecs: Debian's imgcodecs
// links GDAL and with it some 120 shared libraries, which every mmprint command would load at
// start-up (+0.1 s, +40 MB resident) for the sake of this one encoder.
class PngWriter {
 public:
  explicit PngWriter(AtomicFile& out) : out_(out) {}

  // `image`: 8-bit BGR, as OpenCV draws it.
  void write(const cv::Mat& image) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.cols);
    png.height = static_cast<png_uint_32>(image.rows);
    png.format = PNG_FORMAT_BGR;
    const auto stride = static_cast<png_int_32>(image.step[0]);
    png_alloc_size_t size = 0;
    // First the size it needs, then the encoding itself.
    if (png_image_write_get_memory_size(png, size, 0, image.data, stride, nullptr) == 0 ||
        size == 0)
      throw Error(fmt::format("{}: error: PNG encoding failed: {}", out_.path(), png.message));
    std::string bytes(size, '\0');
    if (png_image_write_to_memory(&png, bytes.data(), &size, 0, image.data, stride, nullptr) == 0)
      throw Error(fmt::format("{}: error: PNG encoding failed: {}", out_.path(), png.message));
    png_image_free(&png);
    out_.write(std::string_view(bytes.data(), size));
  }

 private:
  AtomicFile& out_;
};

// ---------------------------------------------------------------------------------- raster

class RasterCanvas final : public Canvas {
 public:
  RasterCanvas(int width, int height, AtomicFile& out)
      : Canvas(width, height),
        out_(out),
        image_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)) {}

  void polyline(std::span<const Point> points, const Pen& pen) override {
    if (points.size() < 2) return;
    if (pen.dashed) {
      dashed(points, pen);
      return;
    }
    to_cv(points);
    const cv::Point* p = fixed_.data();
    const int n = static_cast<int>(fixed_.size());
    cv::polylines(image_, &p, &n, 1, false, bgr(pen.color), thickness(pen), cv::LINE_AA, kShift);
  }

  void fill_polygon(std::span<const Point> points, Rgb fill) override {
    if (points.size() < 3) return;
    to_cv(points);
    const cv::Point* p = fixed_.data();
    const int n = static_cast<int>(fixed_.size());
    cv::fillPoly(image_, &p, &n, 1, bgr(fill), cv::LINE_AA, kShift);
  }

  void rect(Point a, Point b, std::optional<Rgb> fill, std::optional<Pen> stroke) override {
    if (fill) {
      // Whole pixels: a filled box is a background, anti-aliased edges would only blur it.
      const cv::Point p(static_cast<int>(std::floor(clamp(a.x))),
                        static_cast<int>(std::floor(clamp(a.y))));
      const cv::Point q(static_cast<int>(std::ceil(clamp(b.x))) - 1,
                        static_cast<int>(std::ceil(clamp(b.y))) - 1);
      cv::rectangle(image_, p, q, bgr(*fill), cv::FILLED);
    }
    if (stroke) {
      const Point corners[5] = {a, {b.x, a.y}, b, {a.x, b.y}, a};
      polyline(corners, *stroke);
    }
  }

  void circle(Point c, double radius, std::optional<Rgb> fill, std::optional<Pen> stroke) override {
    to_cv(std::span<const Point>(&c, 1));
    const int r = static_cast<int>(std::lround(radius * kOne));
    if (fill) cv::circle(image_, fixed_[0], r, bgr(*fill), cv::FILLED, cv::LINE_AA, kShift);
    if (stroke)
      cv::circle(image_, fixed_[0], r, bgr(stroke->color), thickness(*stroke), cv::LINE_AA, kShift);
  }

  void text(Point baseline, std::string_view s, double size, Rgb color, Align align,
            bool bold) override {
    if (s.empty()) return;
    const std::string str(s);
    double x = baseline.x;
    if (align != Align::left) {  // by the width this font really has
      const double w = hershey_width(s, size, bold);
      x -= align == Align::center ? w / 2 : w;
    }
    const cv::Point at(static_cast<int>(std::lround(clamp(x))),
                       static_cast<int>(std::lround(clamp(baseline.y))));
    for (int i = 0; i < (doubled(size, bold) ? 2 : 1); ++i)
      cv::putText(image_, str, at + cv::Point(i, 0), kFont, font_scale(size), bgr(color),
                  font_thickness(size, bold), cv::LINE_AA);
  }

  void finish() override {
    PngWriter(out_).write(image_);
    out_.commit();
  }

 private:
  // OpenCV draws anti-aliased shapes at sub-pixel positions given in fixed point.
  static constexpr int kShift = 4;
  static constexpr double kOne = 1 << kShift;

  static cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }
  static int thickness(const Pen& pen) {
    return std::max(1, static_cast<int>(std::lround(pen.width)));
  }
  // Far outside the image is as good as infinitely far, and keeps the fixed point in an int.
  double clamp(double v) const {
    const double limit = 4.0 * std::max(width(), height());
    return std::isfinite(v) ? std::clamp(v, -limit, limit) : 0.0;
  }
  // OpenCV puts pixel i's centre at i, this interface at i + 0.5.
  void to_cv(std::span<const Point> points) {
    fixed_.clear();
    for (const Point& p : points)
      fixed_.emplace_back(static_cast<int>(std::lround((clamp(p.x) - 0.5) * kOne)),
                          static_cast<int>(std::lround((clamp(p.y) - 0.5) * kOne)));
  }
  void dashed(std::span<const Point> points, const Pen& pen) {
    const double on = 6 * std::max(1.0, pen.width), off = 4 * std::max(1.0, pen.width);
    Pen solid = pen;
    solid.dashed = false;
    double phase = 0;  // distance into the current dash + gap period
    for (std::size_t i = 1; i < points.size(); ++i) {
      const Point a = points[i - 1], b = points[i];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      double s = 0;
      while (s < len) {
        const bool drawing = phase < on;
        const double step = std::min(len - s, drawing ? on - phase : on + off - phase);
        if (drawing) {
          const Point p[2] = {
              {a.x + (b.x - a.x) * s / len, a.y + (b.y - a.y) * s / len},
              {a.x + (b.x - a.x) * (s + step) / len, a.y + (b.y - a.y) * (s + step) / len}};
          polyline(p, solid);
        }
        s += step;
        phase = std::fmod(phase + step, on + off);
      }
    }
  }

  AtomicFile& out_;
  cv::Mat image_;
  std::vector<cv::Point> fixed_;
};

// ------------------------------------------------------------------------------------- SVG

class SvgCanvas final : public Canvas {
 public:
  SvgCanvas(int width, int height, AtomicFile& out) : Canvas(width, height), out_(out) {
    put("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
        "viewBox=\"0 0 {0} {1}\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\">\n"
        "<rect width=\"{0}\" height=\"{1}\" fill=\"#ffffff\"/>\n",
        width, height);
  }

  // Consecutive polylines with the same pen share one <g> carrying the style: a long path
  // arrives as many short pieces, and repeating the style on each would double the file.
  void polyline(std::span<const Point> points, const Pen& pen) override {
    if (points.size() < 2) return;
    open_group(pen);
    buffer_.append(std::string_view("<polyline points=\""));
    coordinates(points);
    buffer_.append(std::string_view("\"/>\n"));
    maybe_flush();
  }

  void fill_polygon(std::span<const Point> points, Rgb fill) override {
    if (points.size() < 3) return;
    close_group();
    buffer_.append(std::string_view("<polygon points=\""));
    coordinates(points);
    put("\" fill=\"{}\"/>\n", hex(fill));
    maybe_flush();
  }

  void rect(Point a, Point b, std::optional<Rgb> fill, std::optional<Pen> stroke) override {
    close_group();
    put("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"", num(a.x), num(a.y), num(b.x - a.x),
        num(b.y - a.y));
    paint(fill, stroke);
  }

  void circle(Point c, double radius, std::optional<Rgb> fill, std::optional<Pen> stroke) override {
    close_group();
    put("<circle cx=\"{}\" cy=\"{}\" r=\"{}\"", num(c.x), num(c.y), num(radius));
    paint(fill, stroke);
  }

  void text(Point baseline, std::string_view s, double size, Rgb color, Align align,
            bool bold) override {
    if (s.empty()) return;
    close_group();
    // `size` is a cap height; sans-serif capitals are about 0.72 em.
    put("<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"{}\"{}{}>", num(baseline.x),
        num(baseline.y), num(size / 0.72), hex(color),
        align == Align::left     ? ""
        : align == Align::center ? " text-anchor=\"middle\""
                                 : " text-anchor=\"end\"",
        bold ? " font-weight=\"bold\"" : "");
    for (const char c : s) {
      switch (c) {
        case '&':
          buffer_.append(std::string_view("&amp;"));
          break;
        case '<':
          buffer_.append(std::string_view("&lt;"));
          break;
        case '>':
          buffer_.append(std::string_view("&gt;"));
          break;
        case '"':
          buffer_.append(std::string_view("&quot;"));
          break;
        default:
          buffer_.push_back(c);
      }
    }
    buffer_.append(std::string_view("</text>\n"));
    maybe_flush();
  }

  void finish() override {
    close_group();
    buffer_.append(std::string_view("</svg>\n"));
    flush();
    out_.commit();
  }

 private:
  template <typename... Args>
  void put(fmt::format_string<Args...> f, Args&&... args) {
    fmt::format_to(std::back_inserter(buffer_), f, std::forward<Args>(args)...);
  }
  static std::string hex(Rgb c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); }
  // A tenth of a pixel is finer than any viewer shows; "12" rather than "12.0" keeps it short.
  static std::string num(double v) {
    if (!std::isfinite(v)) v = 0;
    if (std::abs(v) < 0.05) v = 0;  // no "-0"
    std::string s = fmt::format("{:.1f}", v);
    if (s.size() >= 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
    return s;
  }
  void coordinates(std::span<const Point> points) {
    bool first = true;
    for (const Point& p : points) {
      if (!first) buffer_.push_back(' ');
      first = false;
      put("{},{}", num(p.x), num(p.y));
    }
  }
  static std::string stroke_attributes(const Pen& pen) {
    return fmt::format(" stroke=\"{}\" stroke-width=\"{}\"{}", hex(pen.color), num(pen.width),
                       pen.dashed ? " stroke-dasharray=\"6 4\"" : "");
  }
  void paint(std::optional<Rgb> fill, std::optional<Pen> stroke) {
    put(" fill=\"{}\"{}/>\n", fill ? hex(*fill) : std::string("none"),
        stroke ? stroke_attributes(*stroke) : std::string());
    maybe_flush();
  }
  void open_group(const Pen& pen) {
    const std::string style = stroke_attributes(pen);
    if (in_group_ && style == group_style_) return;
    close_group();
    put("<g fill=\"none\" stroke-linejoin=\"round\" stroke-linecap=\"round\"{}>\n", style);
    group_style_ = style;
    in_group_ = true;
  }
  void close_group() {
    if (!in_group_) return;
    buffer_.append(std::string_view("</g>\n"));
    in_group_ = false;
  }
  void maybe_flush() {
    if (buffer_.size() > (1 << 16)) flush();
  }
  void flush() {
    out_.write(std::string_view(buffer_.data(), buffer_.size()));
    buffer_.clear();
  }

  AtomicFile& out_;
  fmt::memory_buffer buffer_;
  bool in_group_ = false;
  std::string group_style_;
};

// The advance of `s` in a typical sans-serif font (DejaVu Sans, which SVG viewers on Linux
// mostly pick), from a few classes of character widths [em].
double sans_width(std::string_view s, double size, bool bold) {
  double em = 0;
  for (const char c : s) {
    if (std::string_view(" .,:;!|'()[]ijlrtf-").find(c) != std::string_view::npos)
      em += 0.36;
    else if (std::isupper(static_cast<unsigned char>(c)) || c == 'm' || c == 'w')
      em += 0.76;
    else
      em += 0.62;
  }
  return em * (bold ? 1.1 : 1.0) * size / 0.72;  // the SVG backend's font-size is size / 0.72
}

}  // namespace

// The wider of the raster font and a sans-serif estimate: layout made with it does not overlap
// in either backend.
double Canvas::text_width(std::string_view s, double size, bool bold) {
  return std::max(hershey_width(s, size, bold), sans_width(s, size, bold));
}

std::unique_ptr<Canvas> make_canvas(Format format, int width, int height, AtomicFile& out) {
  if (format == Format::svg) return std::make_unique<SvgCanvas>(width, height, out);
  return std::make_unique<RasterCanvas>(width, height, out);
}

}  // namespace mmprint::host::plot
