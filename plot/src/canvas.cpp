#include "mmprint/plot/canvas.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <exception>
#include <numbers>
#include <string>

#include "mmprint/core/atomic_file.hpp"
#include "mmprint/core/error.hpp"

namespace mmprint::plot {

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

// Named, not "sans-serif": fontconfig's choice for that follows what else is installed (Noto
// Sans, once a slicer brought it, whose bold the toy API drew no wider). scripts/setup.sh
// installs fonts-dejavu-core; without it fontconfig substitutes its nearest sans.
constexpr const char* kFontFamily = "DejaVu Sans";
constexpr std::size_t kWriteSize = 1 << 16;        // [bytes] gathered before a write(2)

// `s` as valid UTF-8: cairo refuses a whole string (and then every later call) for one bad
// byte, and a file name in a title may hold any. Each byte that does not start a well-formed
// sequence (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF) becomes U+FFFD.
std::string valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
    const unsigned char b = byte(0);
    std::size_t n = 0;        // bytes in the sequence
    unsigned char lo = 0x80;  // the second byte's range, narrower after some lead bytes
    unsigned char hi = 0xBF;
    if (b < 0x80) {
      n = 1;
    } else if (b >= 0xC2 && b <= 0xDF) {
      n = 2;
    } else if (b >= 0xE0 && b <= 0xEF) {
      n = 3;
      if (b == 0xE0) lo = 0xA0;  // overlong
      if (b == 0xED) hi = 0x9F;  // surrogates
    } else if (b >= 0xF0 && b <= 0xF4) {
      n = 4;
      if (b == 0xF0) lo = 0x90;  // overlong
      if (b == 0xF4) hi = 0x8F;  // beyond U+10FFFF
    }
    bool ok = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k) {
      const unsigned char c = byte(k);
      ok = k == 1 ? c >= lo && c <= hi : c >= 0x80 && c <= 0xBF;
    }
    if (ok) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      out.append("\xEF\xBF\xBD");
      ++i;
    }
  }
  return out;
}

// A line of an odd whole width on a pixel edge would blur over two pixels at half strength: on
// the pixels' centres it covers whole ones. Axis-aligned lines (grid, ticks, frames) only.
double crisp(double v, double width) {
  const double w = std::round(width);
  if (std::abs(width - w) > 1e-6 || std::fmod(w, 2.0) != 1.0) return v;
  return std::floor(v) + 0.5;
}

}  // namespace

// cairo hands its output over in small pieces (a PNG chunk, an SVG element); AtomicFile makes
// one write(2) a call, so they are gathered into large ones. Nothing may be thrown through
// cairo's C: an error is kept for finish() to rethrow.
class Canvas::Sink {
 public:
  explicit Sink(AtomicFile& out) : out_(out) {}

  static cairo_status_t write(void* sink, const unsigned char* data, unsigned int length) {
    Sink& s = *static_cast<Sink*>(sink);
    if (s.discard) return CAIRO_STATUS_SUCCESS;
    try {
      s.pending_.append(reinterpret_cast<const char*>(data), length);
      if (s.pending_.size() >= kWriteSize) s.flush();
    } catch (...) {
      s.error_ = std::current_exception();
      return CAIRO_STATUS_WRITE_ERROR;
    }
    return CAIRO_STATUS_SUCCESS;
  }
  void flush() {
    out_.write(pending_);
    pending_.clear();
  }
  void rethrow_error() const {
    if (error_) std::rethrow_exception(error_);
  }

  bool discard = false;  // the canvas is destroyed unfinished: cairo's last output goes nowhere

 private:
  AtomicFile& out_;
  std::string pending_;  // not yet handed to out_
  std::exception_ptr error_;
};

Canvas::Canvas(Format format, int width, int height, AtomicFile& out)
    : format_(format),
      width_(width),
      height_(height),
      out_(out),
      sink_(std::make_unique<Sink>(out)) {
  if (format == Format::png) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  } else {
    surface_ = cairo_svg_surface_create_for_stream(&Sink::write, sink_.get(), width, height);
    // cairo's default unit is the point: 1600 pt would show as 2133 px.
    cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PX);
  }
  cr_ = cairo_create(surface_);
  // Unhinted metrics: advances scale with the size and are the same on both surfaces, so a
  // layout measured on one fits the other.
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_SLIGHT);
  cairo_set_font_options(cr_, options);
  cairo_font_options_destroy(options);

  cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  constexpr double kProbe = 100;  // [em size] large enough for the ratio to be exact
  cairo_set_font_size(cr_, kProbe);
  cairo_text_extents_t capital{};
  cairo_text_extents(cr_, "H", &capital);
  if (capital.height > 0) cap_height_ = capital.height / kProbe;

  set_color({255, 255, 255});
  cairo_paint(cr_);
  const cairo_status_t status = cairo_status(cr_);
  if (status != CAIRO_STATUS_SUCCESS) {
    sink_->discard = true;
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
    throw Error(fmt::format("{}: error: cannot draw a {}x{} px image: {}", out_.path(), width,
                            height, cairo_status_to_string(status)));
  }
}

Canvas::~Canvas() {
  sink_->discard = true;  // an unfinished SVG surface writes itself out when destroyed
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::set_color(Rgb c) { cairo_set_source_rgb(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0); }

void Canvas::stroke(const Pen& pen) {
  set_color(pen.color);
  cairo_set_line_width(cr_, pen.width);
  if (pen.dashed) {
    // Dashes and gaps grow with the width; butt ends keep them their length.
    const double unit = std::max(1.0, pen.width);
    const std::array<double, 2> dashes = {6 * unit, 4 * unit};
    cairo_set_dash(cr_, dashes.data(), dashes.size(), 0);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
  } else {
    cairo_set_dash(cr_, nullptr, 0, 0);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  }
  cairo_stroke(cr_);
}

void Canvas::polyline(std::span<const Point> points, const Pen& pen) {
  if (points.size() < 2) return;
  cairo_new_path(cr_);
  if (points.size() == 2 && (points[0].x == points[1].x || points[0].y == points[1].y)) {
    Point a = points[0], b = points[1];
    if (a.x == b.x) a.x = b.x = crisp(a.x, pen.width);
    if (a.y == b.y) a.y = b.y = crisp(a.y, pen.width);
    cairo_move_to(cr_, a.x, a.y);
    cairo_line_to(cr_, b.x, b.y);
  } else {
    cairo_move_to(cr_, points[0].x, points[0].y);
    for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr_, points[i].x, points[i].y);
  }
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  stroke(pen);
}

void Canvas::fill_polygon(std::span<const Point> points, Rgb fill) {
  if (points.size() < 3) return;
  cairo_new_path(cr_);
  cairo_move_to(cr_, points[0].x, points[0].y);
  for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr_, points[i].x, points[i].y);
  cairo_close_path(cr_);
  set_color(fill);
  cairo_fill(cr_);
}

void Canvas::rect(Point a, Point b, std::optional<Rgb> fill, std::optional<Pen> stroke_pen) {
  if (fill) {
    cairo_new_path(cr_);
    cairo_rectangle(cr_, a.x, a.y, b.x - a.x, b.y - a.y);
    set_color(*fill);
    cairo_fill(cr_);
  }
  if (stroke_pen) {
    const double w = stroke_pen->width;
    const Point p{crisp(a.x, w), crisp(a.y, w)}, q{crisp(b.x, w), crisp(b.y, w)};
    cairo_new_path(cr_);
    cairo_rectangle(cr_, p.x, p.y, q.x - p.x, q.y - p.y);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_MITER);
    stroke(*stroke_pen);
  }
}

void Canvas::circle(Point c, double radius, std::optional<Rgb> fill,
                    std::optional<Pen> stroke_pen) {
  cairo_new_path(cr_);
  cairo_arc(cr_, c.x, c.y, radius, 0, 2 * std::numbers::pi);
  if (fill) {
    set_color(*fill);
    cairo_fill_preserve(cr_);
  }
  if (stroke_pen) stroke(*stroke_pen);
  cairo_new_path(cr_);
}

void Canvas::set_font(double size, bool bold) {
  cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size / cap_height_);
}

void Canvas::text(Point baseline, std::string_view s, double size, Rgb color, Align align,
                  bool bold) {
  if (s.empty()) return;
  const std::string utf8 = valid_utf8(s);
  set_font(size, bold);
  double x = baseline.x;
  if (align != Align::left) {
    cairo_text_extents_t e{};
    cairo_text_extents(cr_, utf8.c_str(), &e);
    x -= align == Align::center ? e.x_advance / 2 : e.x_advance;
  }
  cairo_new_path(cr_);
  cairo_move_to(cr_, x, baseline.y);
  set_color(color);
  cairo_show_text(cr_, utf8.c_str());
  cairo_new_path(cr_);
}

double Canvas::text_width(std::string_view s, double size, bool bold) {
  if (s.empty()) return 0;
  const std::string utf8 = valid_utf8(s);
  set_font(size, bold);
  cairo_text_extents_t e{};
  cairo_text_extents(cr_, utf8.c_str(), &e);
  return e.x_advance;
}

void Canvas::check(int status, std::string_view what) {
  sink_->rethrow_error();  // AtomicFile's own message names the file
  if (status != CAIRO_STATUS_SUCCESS)
    throw Error(fmt::format("{}: error: {} failed: {}", out_.path(), what,
                            cairo_status_to_string(static_cast<cairo_status_t>(status))));
}

void Canvas::finish() {
  check(cairo_status(cr_), "drawing");
  if (format_ == Format::png) {
    cairo_surface_flush(surface_);
    check(cairo_surface_write_to_png_stream(surface_, &Sink::write, sink_.get()), "PNG encoding");
  } else {
    cairo_surface_finish(surface_);  // the SVG surface writes the whole document now
    check(cairo_surface_status(surface_), "SVG writing");
  }
  sink_->flush();
  out_.commit();
}

}  // namespace mmprint::plot
