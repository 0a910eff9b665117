// The drawing surface of `mmprint plot`, on cairo: an image surface written as PNG, or an SVG
// surface, both streamed into an AtomicFile when the figure is finished. Text is set in a real
// sans-serif font (fontconfig's choice, DejaVu Sans on Debian) and may be any UTF-8.
//
// Coordinates are pixels from the top-left corner of the image, y downwards, as in cairo and
// SVG: the pixel (i, j) covers [i, i+1) × [j, j+1).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

using cairo_t = struct _cairo;
using cairo_surface_t = struct _cairo_surface;

namespace mmprint {
class AtomicFile;
}

namespace mmprint::plot {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct Point {
  double x = 0, y = 0;  // [px]
};

struct Pen {
  Rgb color;
  double width = 1.0;  // [px]
  bool dashed = false;
};

enum class Align { left, center, right };

enum class Format { png, svg };

// The format a file name asks for, from its extension (case-insensitive); nullopt if unknown.
std::optional<Format> format_of(const std::string& path);

class Canvas {
 public:
  // A white `width`×`height` px canvas that finish() writes to `out` (which must outlive it).
  // Throws mmprint::Error if cairo cannot make the surface.
  Canvas(Format format, int width, int height, AtomicFile& out);
  ~Canvas();  // without finish(), nothing more is written to `out`
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  void polyline(std::span<const Point> points, const Pen& pen);
  void fill_polygon(std::span<const Point> points, Rgb fill);
  void rect(Point top_left, Point bottom_right, std::optional<Rgb> fill, std::optional<Pen> stroke);
  void circle(Point centre, double radius, std::optional<Rgb> fill, std::optional<Pen> stroke);
  void line(Point a, Point b, const Pen& pen) {
    const Point p[2] = {a, b};
    polyline(p, pen);
  }
  // `s` in UTF-8 (a byte that is not is drawn as U+FFFD); `size` is the height of a capital
  // letter [px]; `baseline` the left, centre or right end of the text's baseline.
  void text(Point baseline, std::string_view s, double size, Rgb color, Align align,
            bool bold = false);
  // The advance of `s` at `size` [px], as text() sets it on this canvas.
  double text_width(std::string_view s, double size, bool bold = false);

  // Writes the image to the output file and commits it; throws mmprint::Error on failure.
  void finish();

 private:
  void set_font(double size, bool bold);
  void stroke(const Pen& pen);
  void set_color(Rgb c);
  // Throws mmprint::Error for an error cairo met (drawing or writing), or the write's own.
  void check(int status, std::string_view what);

  class Sink;  // cairo's output stream into `out`

  Format format_;
  int width_, height_;
  AtomicFile& out_;
  std::unique_ptr<Sink> sink_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  double cap_height_ = 0.73;  // [em] of the font cairo found, measured once
};

}  // namespace mmprint::plot
