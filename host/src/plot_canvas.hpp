// The drawing surface of `mmprint plot`: one small interface, two backends. The figure is
// drawn once by plot_command.cpp; a raster backend (OpenCV, encoded as PNG) and an
// SVG backend (text, streamed to the output as it is drawn) turn the calls into a file.
//
// Coordinates are pixels from the top-left corner of the image, y downwards, as in SVG: the
// pixel (i, j) covers [i, i+1) × [j, j+1).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mmprint::host {

class AtomicFile;

namespace plot {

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
  Canvas(int width, int height) : width_(width), height_(height) {}
  virtual ~Canvas() = default;
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  virtual void polyline(std::span<const Point> points, const Pen& pen) = 0;
  virtual void fill_polygon(std::span<const Point> points, Rgb fill) = 0;
  virtual void rect(Point top_left, Point bottom_right, std::optional<Rgb> fill,
                    std::optional<Pen> stroke) = 0;
  virtual void circle(Point centre, double radius, std::optional<Rgb> fill,
                      std::optional<Pen> stroke) = 0;
  // `size` is the height of a capital letter [px]; `baseline` the left, centre or right end
  // of the text's baseline. ASCII only: the raster backend's Hershey font has nothing else.
  virtual void text(Point baseline, std::string_view s, double size, Rgb color, Align align,
                    bool bold = false) = 0;
  // Writes the image to the output file and commits it; throws mmprint::Error on failure.
  virtual void finish() = 0;

  void line(Point a, Point b, const Pen& pen) {
    const Point p[2] = {a, b};
    polyline(p, pen);
  }
  // The room `s` takes at `size` [px] in either backend (the wider of the raster font and a
  // sans-serif estimate), for layout: text placed with it overlaps in neither.
  static double text_width(std::string_view s, double size, bool bold = false);

 private:
  int width_, height_;
};

// A canvas writing `out` (which must outlive it) in `format`, white and `width`×`height` px.
std::unique_ptr<Canvas> make_canvas(Format format, int width, int height, AtomicFile& out);

}  // namespace plot
}  // namespace mmprint::host
