// The picture of a trajectory CSV, to look at before trusting the robot with a print. Left,
// the top view: the nozzle path (printing and travel apart) and the platform path with its
// heading. Right, the arm's joint positions and the five quasi-velocities over time, each
// against the limits of the robot configuration.
//
// Constant memory whatever the length of the CSV: a first pass finds the extents, the time
// range and what exceeds a limit; a second pass draws. The paths go to the canvas as they are
// read, decimated to whole pixels and skipping what is already drawn (a print retraces its
// outline layer after layer); the time series are reduced to the first, last, smallest and
// largest value of each pixel column, which draws exactly what every sample would.
#include "mmprint/plot/trajectory_figure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mmprint/core/csv_columns.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/plot/console.hpp"
#include "mmprint/plot/kit.hpp"

namespace mmprint::plot {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;  // [deg/rad], for labels only

// ----------------------------------------------------------------------------- the CSV

// The columns the picture needs; any others in the file are skipped unread.
enum Col : int {
  kT,
  kX,
  kY,
  kZ,
  kXq,
  kYq,
  kTheta,
  kRot,
  kZq,
  kRq,
  kV,
  kOmega,
  kRotDot,
  kZDot,
  kRDot,
  kE,
  kColumns
};
constexpr std::array<std::string_view, kColumns> kColumnName = {
    "t",   "x",   "y", "z",     "x_q",     "y_q",   "theta_q", "rot_q",
    "z_q", "r_q", "v", "omega", "rot_dot", "z_dot", "r_dot",   "e"};
using Row = std::array<double, kColumns>;

// The trajectory CSV, by the columns the picture needs.
class TrajectoryReader : public CsvColumns {
 public:
  explicit TrajectoryReader(const std::string& path)
      : CsvColumns(path, kColumnName, "a trajectory CSV written by 'mmprint dry-run'") {}
  bool next(Row& row) { return CsvColumns::next(row); }
};

// ------------------------------------------------------------------- what is plotted

// One time series and its limits: SI inside, `to_unit` converts for the labels.
struct Series {
  Col col;
  const char* name;
  const char* what;
  const char* unit;
  double to_unit;
  double lo, hi;  // [SI] the stroke, or ± the velocity limit
  bool velocity;
};
constexpr int kSeries = 8;
constexpr int kJointSeries = 3;  // the first three are positions, the rest velocities

std::array<Series, kSeries> series_of(const JointLimits& l) {
  const QuasiLimits& v = l.velocity;
  return {{
      {kRot, "rot_q", "revolute joint", "°", kDeg, l.rot_q[0], l.rot_q[1], false},
      {kZq, "z_q", "vertical leadscrew", "mm", 1e3, l.z_q[0], l.z_q[1], false},
      {kRq, "r_q", "horizontal leadscrew", "mm", 1e3, l.r_q[0], l.r_q[1], false},
      {kV, "v", "platform speed", "mm/s", 1e3, -v.v, v.v, true},
      {kOmega, "omega", "platform turn rate", "°/s", kDeg, -v.omega, v.omega, true},
      {kRotDot, "rot_dot", "revolute joint speed", "°/s", kDeg, -v.rot_dot, v.rot_dot, true},
      {kZDot, "z_dot", "vertical leadscrew speed", "mm/s", 1e3, -v.z_dot, v.z_dot, true},
      {kRDot, "r_dot", "horizontal leadscrew speed", "mm/s", 1e3, -v.r_dot, v.r_dot, true},
  }};
}

// Samples beyond a limit. The controller saturates at the limit itself, and the CSV's
// decimals round it, so a hair beyond (a millionth of the stroke) does not count.
struct Excess {
  std::uint64_t samples = 0;
  double first_t = 0;
  double worst = 0;  // [SI] the value farthest beyond the limit
  void check(const Series& s, double t, double value) {
    const double tolerance = 1e-6 * std::max(s.hi - s.lo, 1e-9);
    const double beyond = std::max(value - s.hi, s.lo - value);
    if (beyond <= tolerance) return;
    if (samples == 0 || beyond > std::max(worst - s.hi, s.lo - worst)) worst = value;
    if (samples++ == 0) first_t = t;
  }
};

// A row's e advances: the extruder pushes filament, so the nozzle prints on the way there.
constexpr double kMinAdvance = 1e-9;  // [mm of filament]
bool advances(const Row& previous, const Row& row) { return row[kE] - previous[kE] > kMinAdvance; }

// What the first pass learns.
struct Scan {
  std::uint64_t rows = 0;
  Row first{}, last{};
  Range t, nozzle_x, nozzle_y, nozzle_z, platform_x, platform_y, heading;
  Range print_x, print_y;  // [m] where the nozzle prints
  std::array<Range, kSeries> value;
  std::array<Excess, kSeries> excess;
  double printed = 0, travel = 0, platform_path = 0;  // [m]
  std::uint64_t backwards_line = 0;                   // first line where t decreases (0: never)
};

// ------------------------------------------------------------------------------ layout

// Where everything goes, scaled from the 1600×1200 design so other sizes look alike.
struct Layout : TypeScale {
  double line = 17;                          // [px] line spacing of the figures
  Box left;                                  // the top views, the legend and the figures
  std::array<Box, kSeries> panel;            // plot areas of the time series
  std::array<double, 2> group_baseline{};
};

Layout layout_for(int width, int height) {
  Layout L;
  static_cast<TypeScale&>(L) = type_scale(width, height);
  const double s = L.s;
  L.line = 17 * s;
  const double m = 14 * s;
  const double top = m + L.title + 22 * s;  // below the title line
  const double split = std::round(0.55 * width);
  L.left = {m, top, split - m, height - m};

  // Right: two groups of panels, each with a heading and, under its last panel, the time
  // tick labels.
  const double group_h = 24 * s, header_h = 17 * s, gap = 7 * s, ticks_h = 22 * s;
  const double plot_h =
      (height - top - m - 2 * (group_h + ticks_h) - kSeries * (header_h + gap)) / kSeries;
  const double x0 = split + 70 * s, x1 = width - m;
  double y = top;
  for (int i = 0; i < kSeries; ++i) {
    if (i == 0 || i == kJointSeries) {
      L.group_baseline[i == 0 ? 0 : 1] = y + 16 * s;
      y += group_h;
    }
    y += header_h;
    L.panel[i] = {x0, y, x1, y + plot_h};
    y += plot_h + gap;
    if (i == kJointSeries - 1 || i == kSeries - 1) y += ticks_h;
  }
  return L;
}

// -------------------------------------------------------------------------- drawing aids

const Rgb kPrint{31, 78, 156}, kTravel{242, 142, 43}, kPlatform{123, 50, 148},
    kSeriesColor{31, 119, 180}, kLimit{214, 39, 40}, kStart{44, 160, 44}, kEnd{214, 39, 40};

void arrow(Canvas& c, Point from, double angle, double length, Rgb color, double width) {
  // World angles are counter-clockwise with y up; the image's y points down.
  const double dx = std::cos(angle), dy = -std::sin(angle);
  const Point tip{from.x + dx * length, from.y + dy * length};
  const double head = std::max(5.0, length * 0.42), half = head * 0.45;
  const Point base{tip.x - dx * head, tip.y - dy * head};
  c.line(from, base, Pen{color, width});
  const Point tri[3] = {
      tip, {base.x - dy * half, base.y + dx * half}, {base.x + dy * half, base.y - dx * half}};
  c.fill_polygon(tri, color);
}

void start_mark(Canvas& c, Point p, double r, bool filled) {
  c.circle(p, r, filled ? std::optional<Rgb>(kStart) : std::optional<Rgb>(Rgb{255, 255, 255}),
           Pen{filled ? kBlack : kStart, filled ? 1.0 : 2.0});
}
void end_mark(Canvas& c, Point p, double r, bool filled) {
  c.rect({p.x - r, p.y - r}, {p.x + r, p.y + r},
         filled ? std::optional<Rgb>(kEnd) : std::optional<Rgb>(Rgb{255, 255, 255}),
         Pen{filled ? kBlack : kEnd, filled ? 1.0 : 2.0});
}

// ---------------------------------------------------------------------------- top view

// World metres to image pixels: equal scale in x and y, y up.
struct WorldView {
  Box frame;
  double scale = 1;       // [px/m]
  double cx = 0, cy = 0;  // [m] the world point at the frame's centre

  Point px(double x, double y) const {
    return {(frame.x0 + frame.x1) / 2 + (x - cx) * scale,
            (frame.y0 + frame.y1) / 2 - (y - cy) * scale};
  }
  double x_lo() const { return cx - frame.w() / 2 / scale; }
  double x_hi() const { return cx + frame.w() / 2 / scale; }
  double y_lo() const { return cy - frame.h() / 2 / scale; }
  double y_hi() const { return cy + frame.h() / 2 / scale; }
};

// A view of the world box `x` × `y` in `room`: the frame shrinks to the data's aspect (equal
// scale leaves one side short) but never below a third of the room, so that a still robot or
// a straight line still gets a plot rather than a sliver. The frame keeps the room's top,
// and its left side too unless `centred`; it keeps the room's height unless `shorten`
// (what follows it moves up then).
WorldView fit_view(const Box& room, Range x, Range y, double min_span, bool centred, bool shorten) {
  const double sx = std::max(x.hi - x.lo, min_span), sy = std::max(y.hi - y.lo, min_span);
  const double fill = 0.92;  // 4 % margin on each side
  WorldView v;
  v.scale = fill * std::min(room.w() / sx, room.h() / sy);
  v.cx = (x.lo + x.hi) / 2;
  v.cy = (y.lo + y.hi) / 2;
  const double w = std::round(std::clamp(sx * v.scale / fill, room.w() / 3, room.w()));
  const double h =
      shorten ? std::round(std::clamp(sy * v.scale / fill, room.h() / 3, room.h())) : room.h();
  const double x0 = centred ? std::round(room.x0 + (room.w() - w) / 2) : room.x0;
  v.frame = {x0, room.y0, x0 + w, room.y0 + h};
  return v;
}

// The left column: the whole scene from above and, when the print is small in it (a 20 mm
// part on a metre of floor is a few pixels), a zoom on the printing region beside the legend
// and the figures.
constexpr const char* kSceneHeading = "Top view (world frame, equal scale)";
constexpr const char* kZoomHeading = "Printing region (dashed box)";
struct TopViews {
  WorldView scene;
  std::optional<WorldView> zoom;
  Box summary;  // legend and figures
};
constexpr int kLegendRows = 2, kSummaryLines = 11;

TopViews top_views(Canvas& canvas, const Layout& L, const Scan& scan) {
  const double s = L.s;
  const Box& c = L.left;
  const double gutter = 62 * s, head = 40 * s, foot = 40 * s;  // tick labels and headings
  Range x = scan.nozzle_x, y = scan.nozzle_y;
  x.add(scan.platform_x);
  y.add(scan.platform_y);
  const double scene_span = std::max(x.hi - x.lo, y.hi - y.lo);
  const double print_span =
      std::max(scan.print_x.hi - scan.print_x.lo, scan.print_y.hi - scan.print_y.lo);
  TopViews t;
  if (!scan.print_x.empty() && print_span < 0.3 * scene_span) {
    const double lower = 0.42 * c.h();
    t.scene =
        fit_view({c.x0 + gutter, c.y0 + head, c.x1, c.y1 - lower - foot}, x, y, 0.02, true, true);
    const double y0 = t.scene.frame.y1 + foot + 16 * s;
    t.zoom = fit_view({c.x0 + gutter, y0 + head, c.x0 + 0.5 * c.w(), c.y1 - foot}, scan.print_x,
                      scan.print_y, 0.005, false, true);
    const double right = std::max(
        t.zoom->frame.x1, t.zoom->frame.x0 + canvas.text_width(kZoomHeading, L.title, true));
    t.summary = {right + 28 * s, y0 + 12 * s, c.x1, c.y1};
  } else {
    const double summary_h = kLegendRows * 20 * s + kSummaryLines * L.line;
    t.scene = fit_view({c.x0 + gutter, c.y0 + head, c.x1, c.y1 - summary_h - foot}, x, y, 0.02,
                       true, false);
    t.summary = {c.x0, t.scene.frame.y1 + foot + 10 * s, c.x1, c.y1};
  }
  return t;
}

// Which pixels a path of a given colour already covers, a bit per colour: drawing a pixel
// twice in the same colour changes nothing, so the repeats of a print are not drawn (and
// an SVG stays proportional to the picture, not to the print).
class Coverage {
 public:
  Coverage(int width, int height)
      : width_(width), height_(height), bits_(static_cast<std::size_t>(width) * height) {}

  bool covered(Point p, std::uint8_t bit) const {
    const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return false;
    return (bits_[static_cast<std::size_t>(y) * width_ + x] & bit) != 0;
  }
  // Marks the pixels within `radius` of the segment a–b.
  void mark(Point a, Point b, int radius, std::uint8_t bit) {
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
    for (int i = 0; i <= steps; ++i) {
      const double f = static_cast<double>(i) / steps;
      const int x = static_cast<int>(std::floor(a.x + (b.x - a.x) * f));
      const int y = static_cast<int>(std::floor(a.y + (b.y - a.y) * f));
      for (int yy = std::max(0, y - radius); yy <= std::min(height_ - 1, y + radius); ++yy)
        for (int xx = std::max(0, x - radius); xx <= std::min(width_ - 1, x + radius); ++xx)
          bits_[static_cast<std::size_t>(yy) * width_ + xx] |= bit;
    }
  }

 private:
  int width_, height_;
  std::vector<std::uint8_t> bits_;
};

// Clips the segment p–q to the box (Liang–Barsky); false if nothing of it is inside.
bool clip_segment(const Box& b, Point& p, Point& q) {
  const double dx = q.x - p.x, dy = q.y - p.y;
  double t0 = 0, t1 = 1;
  const double den[4] = {-dx, dx, -dy, dy};
  const double num[4] = {p.x - b.x0, b.x1 - p.x, p.y - b.y0, b.y1 - p.y};
  for (int i = 0; i < 4; ++i) {
    if (den[i] == 0) {
      if (num[i] < 0) return false;
      continue;
    }
    const double r = num[i] / den[i];
    if (den[i] < 0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
  }
  const Point a{p.x + t0 * dx, p.y + t0 * dy}, c{p.x + t1 * dx, p.y + t1 * dy};
  p = a;
  q = c;
  return true;
}

// Streams one path to the canvas as polylines: a vertex only every pixel or so, a new piece
// where the colour changes, nothing where that colour is already drawn, and (for a zoom)
// nothing outside the frame.
class PathPen {
 public:
  static constexpr double kStep = 1.0;            // [px] shortest segment drawn
  static constexpr std::size_t kMaxPiece = 4096;  // vertices held before they are drawn

  PathPen(Canvas& canvas, Coverage& coverage, std::vector<Pen> pens,
          std::optional<Box> clip = std::nullopt)
      : canvas_(canvas), coverage_(coverage), pens_(std::move(pens)), clip_(clip) {}

  void add(Point q, int style) {
    if (style_ < 0) {
      style_ = style;
      last_ = q;
      return;
    }
    if (style != style_) {  // the old colour ends at the previous sample, the new one begins
      if (has_pending_) accept(pending_);
      flush();
      style_ = style;
    }
    if (std::hypot(q.x - last_.x, q.y - last_.y) < kStep) {
      pending_ = q;
      has_pending_ = true;
      return;
    }
    accept(q);
  }

  void finish() {
    if (has_pending_) accept(pending_);
    flush();
  }

 private:
  void accept(Point v) {
    has_pending_ = false;
    Point a = last_, b = v;
    last_ = v;
    if (clip_ && !clip_segment(*clip_, a, b)) {
      flush();
      return;
    }
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << style_);
    if (coverage_.covered(a, bit) && coverage_.covered(b, bit)) {
      flush();
      return;
    }
    if (!piece_.empty() && (piece_.back().x != a.x || piece_.back().y != a.y)) flush();
    if (piece_.empty()) piece_.push_back(a);
    piece_.push_back(b);
    if (b.x != v.x || b.y != v.y || piece_.size() >= kMaxPiece) flush();  // leaves the frame
  }
  // Draws the piece, then marks it covered: marking as it grows would make each new vertex
  // look already drawn by the segment just before it.
  void flush() {
    if (piece_.size() >= 2) {
      const Pen& pen = pens_[style_];
      canvas_.polyline(piece_, pen);
      const int radius = std::max(1, static_cast<int>(std::lround(pen.width / 2)));
      const std::uint8_t bit = static_cast<std::uint8_t>(1u << style_);
      for (std::size_t i = 1; i < piece_.size(); ++i)
        coverage_.mark(piece_[i - 1], piece_[i], radius, bit);
    }
    piece_.clear();
  }

  Canvas& canvas_;
  Coverage& coverage_;
  std::vector<Pen> pens_;
  std::optional<Box> clip_;
  std::vector<Point> piece_;
  int style_ = -1;
  Point last_, pending_;
  bool has_pending_ = false;
};

// Decides for each sample whether the nozzle prints on the way to it, and hands the sample to
// each view's pen. A few samples without advance between two that advance are still
// printing: an e written with few decimals does not move at every control period, and the
// colour must not flicker along a line.
class ExtrusionFilter {
 public:
  static constexpr int kGap = 2;  // [samples] the longest pause filled in
  static constexpr int kPrint = 0, kTravel = 1;
  struct Target {
    PathPen* pen;
    const WorldView* view;
  };

  explicit ExtrusionFilter(std::vector<Target> targets) : targets_(std::move(targets)) {}

  // `p` in world metres.
  void add(Point p, bool advanced) {
    if (advanced) {
      release(kPrint);
      emit(p, kPrint);
      after_print_ = true;
    } else if (!after_print_) {
      emit(p, kTravel);
    } else if (held_ < kGap) {
      queue_[held_++] = p;
    } else {  // too long a pause: it was travel after all
      release(kTravel);
      emit(p, kTravel);
      after_print_ = false;
    }
  }
  void finish() {
    release(kTravel);
    for (const Target& t : targets_) t.pen->finish();
  }

 private:
  void emit(Point p, int style) {
    for (const Target& t : targets_) t.pen->add(t.view->px(p.x, p.y), style);
  }
  void release(int style) {
    for (int i = 0; i < held_; ++i) emit(queue_[i], style);
    held_ = 0;
  }

  std::vector<Target> targets_;
  std::array<Point, kGap> queue_{};
  int held_ = 0;
  bool after_print_ = false;
};

// Heading marks along the platform path: one every `spacing` px of path or 30° of turn, but
// not two alike in the same place (a grid of cells by heading), so their number is bounded
// by the picture's size. Kept and drawn last, above the paths.
class HeadingMarks {
 public:
  HeadingMarks(const Box& frame, double spacing, double cell)
      : frame_(frame),
        spacing_(spacing),
        cell_(cell),
        columns_(static_cast<int>(std::ceil(frame.w() / cell)) + 1),
        rows_(static_cast<int>(std::ceil(frame.h() / cell)) + 1),
        seen_(static_cast<std::size_t>(columns_) * rows_) {}

  void add(Point p, double theta) {
    if (!started_) {
      started_ = true;
      place(p, theta);
      return;
    }
    travelled_ += std::hypot(p.x - previous_.x, p.y - previous_.y);
    previous_ = p;
    const double turned = std::abs(std::remainder(theta - mark_theta_, 2 * std::numbers::pi));
    if (travelled_ >= spacing_ || turned >= std::numbers::pi / 6) place(p, theta);
  }

  void draw(Canvas& c, double length, Rgb color, double width) const {
    for (const auto& [p, theta] : marks_) arrow(c, p, theta, length, color, width);
  }

 private:
  void place(Point p, double theta) {
    previous_ = p;
    travelled_ = 0;
    mark_theta_ = theta;
    const int cx = std::clamp(static_cast<int>((p.x - frame_.x0) / cell_), 0, columns_ - 1);
    const int cy = std::clamp(static_cast<int>((p.y - frame_.y0) / cell_), 0, rows_ - 1);
    const double turn = std::remainder(theta, 2 * std::numbers::pi) + std::numbers::pi;
    const int bin = std::clamp(static_cast<int>(turn / (std::numbers::pi / 6)), 0, 11);
    std::uint16_t& seen = seen_[static_cast<std::size_t>(cy) * columns_ + cx];
    if (seen & (1u << bin)) return;
    seen = static_cast<std::uint16_t>(seen | (1u << bin));
    marks_.emplace_back(p, theta);
  }

  Box frame_;
  double spacing_, cell_;
  int columns_, rows_;
  std::vector<std::uint16_t> seen_;  // per cell: a bit per 30° of heading
  std::vector<std::pair<Point, double>> marks_;
  bool started_ = false;
  Point previous_;
  double travelled_ = 0, mark_theta_ = 0;
};

void draw_view_axes(Canvas& c, const Layout& L, const WorldView& v, const std::string& heading) {
  const Box& f = v.frame;
  c.text({f.x0, f.y0 - 24 * L.s}, heading, L.title, kBlack, Align::left, true);
  c.rect({f.x0, f.y0}, {f.x1, f.y1}, Rgb{255, 255, 255}, std::nullopt);
  // One step for both axes, about one label per 90 px of the wider side.
  const double span_mm = units::m_to_mm(std::max(v.x_hi() - v.x_lo(), v.y_hi() - v.y_lo()));
  const double step = nice_step(span_mm, std::max(f.w(), f.h()) / (90 * L.s));
  const Pen grid{kGrid, 1};
  for (const double mm : ticks(units::m_to_mm(v.x_lo()), units::m_to_mm(v.x_hi()), step)) {
    const double x = v.px(units::mm_to_m(mm), 0).x;
    c.line({x, f.y0}, {x, f.y1}, grid);
    c.line({x, f.y1}, {x, f.y1 + 4 * L.s}, Pen{kFrame, 1});
    c.text({x, f.y1 + 6 * L.s + L.small}, tick_label(mm, step), L.small, kText, Align::center);
  }
  for (const double mm : ticks(units::m_to_mm(v.y_lo()), units::m_to_mm(v.y_hi()), step)) {
    const double y = v.px(0, units::mm_to_m(mm)).y;
    c.line({f.x0, y}, {f.x1, y}, grid);
    c.line({f.x0 - 4 * L.s, y}, {f.x0, y}, Pen{kFrame, 1});
    c.text({f.x0 - 7 * L.s, y + L.small / 2}, tick_label(mm, step), L.small, kText, Align::right);
  }
  c.text({(f.x0 + f.x1) / 2, f.y1 + 16 * L.s + 2 * L.small}, "x [mm]", L.font, kText,
         Align::center);
  c.text({f.x0 - 7 * L.s, f.y0 - 8 * L.s}, "y [mm]", L.font, kText, Align::right);
}

// ------------------------------------------------------------------------- time series

// The time series' envelopes, one per series.
class Envelopes {
 public:
  Envelopes(int columns, double t0, double t1) : bins_(kSeries, Envelope(columns, t0, t1)) {}

  void add(std::uint64_t index, const Row& row, const std::array<Series, kSeries>& series) {
    for (int s = 0; s < kSeries; ++s) bins_[s].add(index, row[kT], row[series[s].col]);
  }
  const std::vector<Bin>& bins(int series) const { return bins_[series].bins(); }

 private:
  std::vector<Envelope> bins_;
};

struct TimeAxis {
  double t0, t1;
  double step;
};

void draw_panel(Canvas& c, const Layout& L, const Box& b, const Series& s, const Range& data,
                const Excess& ex, const std::vector<Bin>& bins, const TimeAxis& ta,
                bool tick_labels) {
  // The y range holds the limits and the data: how close the data comes to a limit is the
  // point of the panel.
  double lo = std::min(data.lo, s.lo) * s.to_unit, hi = std::max(data.hi, s.hi) * s.to_unit;
  if (!(hi - lo > 1e-12)) lo -= 1, hi += 1;
  const double pad = 0.08 * (hi - lo);
  lo -= pad;
  hi += pad;
  const auto y_of = [&](double si) { return b.y1 - (si * s.to_unit - lo) / (hi - lo) * b.h(); };

  // Header: name and unit on the left, the range and the verdict on the right.
  const std::string name = fmt::format("{} [{}]", s.name, s.unit);
  c.text({b.x0, b.y0 - 5 * L.s}, name, L.font, kBlack, Align::left, true);
  const double name_w = c.text_width(name, L.font, true);
  const auto value = [&s](double si) { return minus_sign(figure(si * s.to_unit)); };
  const std::string limits = s.velocity
                                 ? fmt::format("limit ±{}", value(s.hi))
                                 : fmt::format("stroke {} … {}", value(s.lo), value(s.hi));
  std::string verdict;
  if (ex.samples > 0) {
    const bool high = ex.worst > s.hi;
    verdict = fmt::format("BEYOND LIMIT from t = {} s, worst {} {} {}", figure(ex.first_t),
                          value(ex.worst), high ? ">" : "<", value(high ? s.hi : s.lo));
  } else
    verdict = fmt::format("{}, {}", range_text(data.lo * s.to_unit, data.hi * s.to_unit), limits);
  // The description of the series gives way to the verdict when both do not fit.
  const double verdict_w = c.text_width(verdict, L.small);
  const double gap = 12 * L.s;
  const std::string what = s.what;
  double left_w = name_w + gap;
  if (left_w + c.text_width(what, L.small) + gap + verdict_w <= b.w()) {
    c.text({b.x0 + left_w, b.y0 - 5 * L.s}, what, L.small, kGrey, Align::left);
    left_w += c.text_width(what, L.small) + gap;
  }
  c.text({b.x1, b.y0 - 5 * L.s}, fit(c, verdict, b.w() - left_w, L.small), L.small,
         ex.samples > 0 ? kLimit : kGrey, Align::right);

  // Grid, then the reference lines, then the data, then the frame over it all.
  c.rect({b.x0, b.y0}, {b.x1, b.y1}, Rgb{255, 255, 255}, std::nullopt);
  draw_time_grid(c, b, ta.t0, ta.t1, ta.step, L.s, L.small, tick_labels);
  draw_value_grid(c, b, lo, hi, L.s, L.small);
  if (s.velocity) c.line({b.x0, y_of(0)}, {b.x1, y_of(0)}, Pen{kZero, 1});
  const Pen limit{kLimit, 1.5 * L.s, true};
  c.line({b.x0, y_of(s.lo)}, {b.x1, y_of(s.lo)}, limit);
  c.line({b.x0, y_of(s.hi)}, {b.x1, y_of(s.hi)}, limit);

  draw_envelope(c, b, bins, y_of, Pen{kSeriesColor, 1.3 * L.s});
  // What goes beyond a limit, over the curve in the limit's colour.
  if (ex.samples > 0) {
    const Pen over{kLimit, 2.5 * L.s};
    const double column_w = b.w() / static_cast<double>(bins.size());
    for (std::size_t i = 0; i < bins.size(); ++i) {
      const Bin& bin = bins[i];
      if (!bin.used) continue;
      const double x = b.x0 + (static_cast<double>(i) + 0.5) * column_w;
      if (bin.max > s.hi)
        c.line({x, y_of(s.hi)}, {x, std::min(y_of(bin.max), y_of(s.hi) - 1)}, over);
      if (bin.min < s.lo)
        c.line({x, y_of(s.lo)}, {x, std::max(y_of(bin.min), y_of(s.lo) + 1)}, over);
    }
  }
  c.rect({b.x0, b.y0}, {b.x1, b.y1}, std::nullopt, Pen{kFrame, 1});
}

// ------------------------------------------------------------------- legend and summary

void draw_summary(Canvas& c, const Layout& L, const Box& b, const Scan& scan,
                  const std::array<Series, kSeries>& series, const std::string& config_name) {
  // The legend: a sample of each mark and its meaning, flowing over as many rows as needed.
  struct Entry {
    int kind;
    const char* label;
  };
  const Entry entries[] = {{0, "printing (extruder advancing)"},
                           {1, "travel"},
                           {2, "platform (x_q, y_q)"},
                           {3, "heading θ_q"},
                           {4, "start"},
                           {5, "end"},
                           {6, "(nozzle filled, platform hollow)"}};
  double x = b.x0, y = b.y0 + 14 * L.s;
  for (const Entry& e : entries) {
    const double sample_w = e.kind == 6 ? 0 : 26 * L.s;
    const double w = sample_w + c.text_width(e.label, L.font) + 18 * L.s;
    if (x + w > b.x1 && x > b.x0) {
      x = b.x0;
      y += 20 * L.s;
    }
    const Point mid{x + sample_w / 2, y - L.font / 2};
    const double end = x + sample_w - 6 * L.s;
    switch (e.kind) {
      case 0:
        c.line({x, mid.y}, {end, mid.y}, Pen{kPrint, 2 * L.s});
        break;
      case 1:
        c.line({x, mid.y}, {end, mid.y}, Pen{kTravel, L.s});
        break;
      case 2:
        c.line({x, mid.y}, {end, mid.y}, Pen{kPlatform, 2 * L.s});
        break;
      case 3:
        arrow(c, {x + 2 * L.s, mid.y}, 0, sample_w - 8 * L.s, kPlatform, 1.5 * L.s);
        break;
      case 4:
        start_mark(c, {mid.x - 3 * L.s, mid.y}, 5 * L.s, true);
        break;
      case 5:
        end_mark(c, {mid.x - 3 * L.s, mid.y}, 4.5 * L.s, true);
        break;
      default:
        break;
    }
    c.text({x + sample_w, y}, e.label, L.font, e.kind == 6 ? kGrey : kText, Align::left);
    x += w;
  }

  // The figures, a short line each (they may share the width with the zoom).
  y += 12 * L.s + L.line;
  const auto line = [&](const std::string& text, Rgb color = kText) {
    c.text({b.x0, y}, fit(c, text, b.w(), L.font), L.font, color, Align::left);
    y += L.line;
  };
  const double duration = scan.t.hi - scan.t.lo;
  line(fmt::format(
      "{}, {}{}", counted(scan.rows, "row"), format_duration(duration),
      scan.rows > 1
          ? fmt::format(", dt {} ms", figure(1e3 * duration / static_cast<double>(scan.rows - 1)))
          : std::string()));
  const auto mm = [](const Range& r) {
    return range_text(units::m_to_mm(r.lo), units::m_to_mm(r.hi));
  };
  line(fmt::format("nozzle x {}, y {} mm", mm(scan.nozzle_x), mm(scan.nozzle_y)));
  line(fmt::format("nozzle z {} mm", mm(scan.nozzle_z)));
  line(fmt::format("path {} m printing, {} m travel", figure(scan.printed), figure(scan.travel)));
  line(fmt::format("filament {} mm", figure(scan.last[kE] - scan.first[kE])));
  line(fmt::format("platform moved {} m, heading {}°", figure(scan.platform_path),
                   range_text(scan.heading.lo * kDeg, scan.heading.hi * kDeg)));
  line(fmt::format("limits of {}", config_name));
  int over = 0;
  std::string others;
  for (int i = 0; i < kSeries; ++i) {
    const Excess& e = scan.excess[i];
    if (e.samples == 0) continue;
    if (over++ < 2) {
      line(fmt::format("{} beyond its limit at {}", series[i].name, counted(e.samples, "sample")),
           kLimit);
    } else {
      others += fmt::format("{}{}", others.empty() ? "" : ", ", series[i].name);
    }
  }
  if (!others.empty()) line(fmt::format("also beyond a limit: {}", others), kLimit);
  if (over == 0) line("all positions and speeds within their limits", kStart);
  if (scan.backwards_line > 0)
    line(fmt::format("t goes backwards at line {}", scan.backwards_line), kLimit);
}

// ----------------------------------------------------------------------------- passes

Scan scan_csv(const std::string& path, const std::array<Series, kSeries>& series) {
  TrajectoryReader csv(path);
  Progress progress("plot: reading", csv.size(), stderr_is_terminal());
  Scan s;
  Row row, previous{};
  while (csv.next(row)) {
    if (s.rows == 0) {
      s.first = row;
    } else {
      const double d = std::hypot(row[kX] - previous[kX], row[kY] - previous[kY]);
      if (advances(previous, row)) {
        s.printed += d;
        s.print_x.add(previous[kX]);
        s.print_x.add(row[kX]);
        s.print_y.add(previous[kY]);
        s.print_y.add(row[kY]);
      } else {
        s.travel += d;
      }
      s.platform_path += std::hypot(row[kXq] - previous[kXq], row[kYq] - previous[kYq]);
      if (row[kT] < previous[kT] && s.backwards_line == 0) s.backwards_line = csv.line();
    }
    s.t.add(row[kT]);
    s.nozzle_x.add(row[kX]);
    s.nozzle_y.add(row[kY]);
    s.nozzle_z.add(row[kZ]);
    s.platform_x.add(row[kXq]);
    s.platform_y.add(row[kYq]);
    s.heading.add(row[kTheta]);
    for (int i = 0; i < kSeries; ++i) {
      const double v = row[series[i].col];
      s.value[i].add(v);
      s.excess[i].check(series[i], row[kT], v);
    }
    previous = row;
    if (++s.rows % kPollRows == 0) {
      progress.update_now(csv.bytes_read());
      if (interrupted()) throw Stopped{};
    }
  }
  if (s.rows == 0) throw InputError({path, 0, 0}, "no data rows after the header");
  s.last = previous;
  return s;
}

void draw(Canvas& c, const std::string& path, const Scan& scan,
          const std::array<Series, kSeries>& series, const std::string& config_name,
          const std::string& title) {
  const Layout L = layout_for(c.width(), c.height());
  c.text({14 * L.s, 14 * L.s + L.title}, fit(c, title, c.width() * 0.6, L.title, true), L.title,
         kBlack, Align::left, true);
  c.text({c.width() - 14 * L.s, 14 * L.s + L.title},
         fmt::format("{}, {}", counted(scan.rows, "row"), format_duration(scan.t.hi - scan.t.lo)),
         L.font, kGrey, Align::right);

  const TopViews views = top_views(c, L, scan);
  const WorldView& scene = views.scene;
  draw_view_axes(c, L, scene, kSceneHeading);
  if (views.zoom) draw_view_axes(c, L, *views.zoom, kZoomHeading);

  // Second pass: the paths go to the canvas as they are read; the time series into bins.
  Coverage coverage(c.width(), c.height());
  const std::vector<Pen> nozzle_pens = {Pen{kPrint, 2 * L.s}, Pen{kTravel, L.s}};
  PathPen scene_pen(c, coverage, nozzle_pens);
  std::optional<PathPen> zoom_pen;
  std::vector<ExtrusionFilter::Target> targets = {{&scene_pen, &scene}};
  if (views.zoom) {
    zoom_pen.emplace(c, coverage, nozzle_pens, views.zoom->frame);
    targets.push_back({&*zoom_pen, &*views.zoom});
  }
  ExtrusionFilter nozzle(std::move(targets));
  PathPen platform_pen(c, coverage, {Pen{}, Pen{}, Pen{kPlatform, 2 * L.s}});
  HeadingMarks marks(scene.frame, 70 * L.s, 14 * L.s);
  Envelopes envelopes(static_cast<int>(std::lround(L.panel[0].w())), scan.t.lo, scan.t.hi);

  TrajectoryReader csv(path);
  Progress progress("plot: drawing", csv.size(), stderr_is_terminal());
  Row row, previous{};
  std::uint64_t rows = 0;
  while (csv.next(row)) {
    nozzle.add({row[kX], row[kY]}, rows > 0 && advances(previous, row));
    const Point base = scene.px(row[kXq], row[kYq]);
    platform_pen.add(base, 2);
    marks.add(base, row[kTheta]);
    envelopes.add(rows, row, series);
    previous = row;
    if (++rows % kPollRows == 0) {
      progress.update_now(csv.bytes_read());
      if (interrupted()) throw Stopped{};
    }
  }
  if (rows != scan.rows)  // the file changed between the passes
    throw InputError({path, 0, 0}, "the file changed while it was read");
  nozzle.finish();
  platform_pen.finish();
  progress.clear();

  // Over the paths: the heading marks, the start and end of both paths, the frames.
  marks.draw(c, 16 * L.s, kPlatform, 1.5 * L.s);
  arrow(c, scene.px(scan.last[kXq], scan.last[kYq]), scan.last[kTheta], 16 * L.s, kPlatform,
        1.5 * L.s);
  start_mark(c, scene.px(scan.first[kXq], scan.first[kYq]), 6 * L.s, false);
  end_mark(c, scene.px(scan.last[kXq], scan.last[kYq]), 5 * L.s, false);
  start_mark(c, scene.px(scan.first[kX], scan.first[kY]), 6 * L.s, true);
  end_mark(c, scene.px(scan.last[kX], scan.last[kY]), 5 * L.s, true);
  c.rect({scene.frame.x0, scene.frame.y0}, {scene.frame.x1, scene.frame.y1}, std::nullopt,
         Pen{kFrame, 1});
  if (views.zoom) {
    const WorldView& z = *views.zoom;
    const auto inside = [&z](Point p) {
      return p.x >= z.frame.x0 && p.x <= z.frame.x1 && p.y >= z.frame.y0 && p.y <= z.frame.y1;
    };
    const Point first = z.px(scan.first[kX], scan.first[kY]);
    const Point last = z.px(scan.last[kX], scan.last[kY]);
    if (inside(first)) start_mark(c, first, 6 * L.s, true);
    if (inside(last)) end_mark(c, last, 5 * L.s, true);
    c.rect({z.frame.x0, z.frame.y0}, {z.frame.x1, z.frame.y1}, std::nullopt, Pen{kFrame, 1});
    // Where the zoom is in the scene.
    c.rect(scene.px(z.x_lo(), z.y_hi()), scene.px(z.x_hi(), z.y_lo()), std::nullopt,
           Pen{kGrey, 1, true});
  }
  draw_summary(c, L, views.summary, scan, series, config_name);

  // The time series.
  const Box& first = L.panel[0];
  TimeAxis ta{scan.t.lo, scan.t.hi > scan.t.lo ? scan.t.hi : scan.t.lo + 1, 0};
  ta.step = nice_step(ta.t1 - ta.t0, first.w() / (85 * L.s));
  c.text({first.x0 - 56 * L.s, L.group_baseline[0]}, "Joint positions (dashed red: stroke limits)",
         L.title, kBlack, Align::left, true);
  c.text({first.x0 - 56 * L.s, L.group_baseline[1]}, "Velocities (dashed red: ± limits)",
         L.title, kBlack, Align::left, true);
  for (int i = 0; i < kSeries; ++i)
    draw_panel(c, L, L.panel[i], series[i], scan.value[i], scan.excess[i], envelopes.bins(i), ta,
               i == kJointSeries - 1 || i == kSeries - 1);
}

}  // namespace

void draw_trajectory_figure(const TrajectoryFigureInput& in, Canvas& c) {
  const std::array<Series, kSeries> series = series_of(in.limits);
  const Scan scan = scan_csv(in.csv, series);
  draw(c, in.csv, scan, series, in.config_name,
       fmt::format("mmprint plot: {}", std::filesystem::path(in.csv).filename().string()));
  c.finish();
  std::string over;
  for (int i = 0; i < kSeries; ++i)
    if (scan.excess[i].samples > 0)
      over += fmt::format("{}{} ({})", over.empty() ? "" : ", ", series[i].name,
                          counted(scan.excess[i].samples, "sample"));
  fmt::print("{}: {}x{} px from {} over {}\n", in.output, c.width(), c.height(),
             counted(scan.rows, "row"), format_duration(scan.t.hi - scan.t.lo));
  if (!over.empty()) fmt::print("  beyond the configured limits: {}\n", over);
}

}  // namespace mmprint::plot
