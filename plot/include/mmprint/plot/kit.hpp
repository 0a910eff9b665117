// What the pictures of `mmprint plot` share: ranges, axis ticks and labels, and the
// per-pixel-column envelope that draws a long time series exactly as every sample would.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mmprint/plot/canvas.hpp"

#include "mmprint/core/stop.hpp"

namespace mmprint::plot {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Rows between looks at the stop request; a pass that sees it throws core's Stopped, as a
// read that a signal woke does.
inline constexpr std::uint64_t kPollRows = 1 << 14;

struct Range {
  double lo = kInf, hi = -kInf;
  void add(double v) {
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
  }
  void add(const Range& r) {
    lo = r.lo < lo ? r.lo : lo;
    hi = r.hi > hi ? r.hi : hi;
  }
  bool empty() const { return lo > hi; }
};

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

// A step of 1, 2 or 5 times a power of ten giving about `count` intervals over `span`.
double nice_step(double span, double count);
// The multiples of `step` within [lo, hi] (at most 200).
std::vector<double> ticks(double lo, double hi, double step);
// A figure for the text: about four significant digits, no exponent for sane values.
std::string figure(double v);
// `number` with its leading '-' as the minus sign U+2212, as wide as a plus: for the figures
// (the terminal keeps the hyphen).
std::string minus_sign(std::string number);
// A tick label with just the decimals the step needs, a minus sign, and no "−0".
std::string tick_label(double v, double step);
// "lo … hi" with the decimals the span needs, the same for both ends, and minus signs.
std::string range_text(double lo, double hi);
// "1 row", "2 000 rows".
std::string counted(std::uint64_t n, const char* noun);
// `s` (UTF-8) cut short with "…" so that it fits in `width` px on `c`.
std::string fit(Canvas& c, std::string s, double width, double size, bool bold = false);

// Per pixel column of a panel: the first, last, smallest and largest sample, and which of
// the two extremes came first. Drawn in time order, these four points per column are the
// picture every sample would draw.
struct Bin {
  double first = 0, last = 0, min = 0, max = 0;
  std::uint64_t min_at = 0, max_at = 0;
  bool used = false;
};

// One series' bins over [t0, t1].
class Envelope {
 public:
  Envelope(int columns, double t0, double t1)
      : t0_(t0), t1_(t1 > t0 ? t1 : t0 + 1), bins_(static_cast<std::size_t>(columns)) {}

  void add(std::uint64_t index, double t, double v);
  const std::vector<Bin>& bins() const { return bins_; }

 private:
  double t0_, t1_;
  std::vector<Bin> bins_;
};

// The envelope's polyline in `plot` (x from the column, y from `y_of` of a value): a dot for
// a single sample.
template <class YOf>
void draw_envelope(Canvas& c, const Box& plot, const std::vector<Bin>& bins, YOf y_of,
                   const Pen& pen) {
  std::vector<Point> points;
  points.reserve(bins.size() * 4);
  const double column_w = plot.w() / static_cast<double>(bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const Bin& bin = bins[i];
    if (!bin.used) continue;
    const double x = plot.x0 + (static_cast<double>(i) + 0.5) * column_w;
    points.push_back({x, y_of(bin.first)});
    const bool min_first = bin.min_at <= bin.max_at;
    points.push_back({x, y_of(min_first ? bin.min : bin.max)});
    points.push_back({x, y_of(min_first ? bin.max : bin.min)});
    points.push_back({x, y_of(bin.last)});
  }
  if (points.size() == 4) {
    c.circle(points[0], 1.5 * pen.width, pen.color, std::nullopt);
  } else if (!points.empty()) {
    c.polyline(points, pen);
  }
}

// The pictures' type sizes, scaled from their 1600×1200 design so other sizes look alike.
struct TypeScale {
  double s = 1;                              // scale of the design
  double title = 15, font = 11, small = 10;  // [px] cap heights
};
TypeScale type_scale(int width, int height);

// A time series panel's grid and axes over the plot area `b`: vertical lines at `t_step` over
// [t0, t1] (their labels and "t [s]" below when `labels`), horizontal ones at a round step over
// the value range [lo, hi] (in the labels' unit) with their labels on the left. `s` is the
// layout's scale, `small` the labels' cap height [px].
void draw_time_grid(Canvas& c, const Box& b, double t0, double t1, double t_step, double s,
                    double small, bool labels);
void draw_value_grid(Canvas& c, const Box& b, double lo, double hi, double s, double small);

inline constexpr Rgb kBlack{0, 0, 0}, kText{40, 40, 40}, kGrey{110, 110, 110}, kGrid{228, 228, 228},
    kFrame{150, 150, 150}, kZero{185, 185, 185};

}  // namespace mmprint::plot
