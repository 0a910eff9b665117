// mmprint plot of a print's log: how the robot followed its plan, in the figures of the
// thesis' results (section 4, figures 7–14): the prismatic joints' errors, the revolute
// joint's error, then x_q, y_q and θ_q over time, each beside its error.
//
// The log (`mmprint print --log`) holds, per control period, what the host measured (the
// odometry EKF's pose, the joints from their encoders) and what it wanted (x_qd … r_qd). With
// the simulator's truth log (`--truth-log`) the figure shows the true robot as well, and then
// the errors are the truth's: true − desired is what the print sees, measured − true is what
// the odometry got wrong (drift the controller cannot see). Without it (a real robot), the
// errors are measured − desired, as in the thesis.
//
// Both files are read in step, twice (ranges and statistics, then the curves), in constant
// memory; their rows must be the same periods.
#include "mmprint/plot/print_figure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mmprint/core/csv_columns.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/plot/console.hpp"
#include "mmprint/plot/kit.hpp"

namespace mmprint::plot {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// The generalised coordinates in the order of the logs' columns.
enum Coord : int { kX, kY, kTheta, kRot, kZ, kR, kCoords };

constexpr std::array<const char*, kCoords> kCoordName = {"x_q",   "y_q", "theta_q",
                                                         "rot_q", "z_q", "r_q"};
constexpr std::array<std::string_view, 1 + 2 * kCoords> kLogColumns = {
    "t",    "x_q",  "y_q",      "theta_q", "rot_q", "z_q", "r_q",
    "x_qd", "y_qd", "theta_qd", "rot_qd",  "z_qd",  "r_qd"};
constexpr std::array<std::string_view, 1 + kCoords> kTruthColumns = {
    "t", "x_q", "y_q", "theta_q", "rot_q", "z_q", "r_q"};

// One period of both logs.
struct Sample {
  double t = 0;
  std::array<double, kCoords> measured{}, desired{}, truth{};
};

// A coordinate's difference: angles wrapped to (−π, π].
double diff(int coord, double a, double b) {
  const double d = a - b;
  return coord == kTheta || coord == kRot ? std::remainder(d, 2 * std::numbers::pi) : d;
}

enum class Of { desired, measured, truth, tracking, estimation };

// A curve: which value of which coordinate, how it is drawn and named.
struct Curve {
  int coord;
  Of of;
  Rgb color;
  bool dashed;
  std::string label;

  double value(const Sample& s, bool have_truth) const {
    switch (of) {
      case Of::desired:
        return s.desired[coord];
      case Of::measured:
        return s.measured[coord];
      case Of::truth:
        return s.truth[coord];
      case Of::tracking:  // what the robot did against what it was asked
        return diff(coord, have_truth ? s.truth[coord] : s.measured[coord], s.desired[coord]);
      case Of::estimation:
        return diff(coord, s.measured[coord], s.truth[coord]);
    }
    return 0;
  }
};

// A panel's unit: its name on the terminal, its symbol in the figure, the factor from SI.
struct Unit {
  const char* name;
  const char* symbol;
  double from_si;
};
constexpr Unit kMm{"mm", "mm", 1e3}, kDegrees{"deg", "°", kDeg};

// `number` followed by the unit's symbol, as typeset: "0.25 mm", but "3.2°".
std::string with_symbol(const std::string& number, const Unit& unit) {
  const bool degrees = std::string_view(unit.symbol) == kDegrees.symbol;
  return fmt::format("{}{}{}", number, degrees ? "" : " ", unit.symbol);
}

struct Panel {
  std::string title;  // "Figure 7: ..."
  Unit unit;
  bool error;  // an error panel: zero line, statistics in the header
  std::vector<Curve> curves;
};

const Rgb kDesired{0, 0, 0}, kMeasured{31, 119, 180}, kTrue{230, 110, 20}, kSecond{44, 160, 44};

std::vector<Panel> panels_for(bool truth) {
  const std::string error_is = truth ? "true − desired" : "measured − desired";
  const auto tracking = [&](int coord, std::string label, Rgb color) {
    return Curve{coord, Of::tracking, color, false, std::move(label)};
  };
  std::vector<Panel> p;
  p.push_back({.title = fmt::format("Figure 7: prismatic joints' errors, {}", error_is),
               .unit = kMm,
               .error = true,
               .curves = {tracking(kZ, "z_q", kTrue), tracking(kR, "r_q", kSecond)}});
  p.push_back({.title = fmt::format("Figure 8: revolute joint's error, {}", error_is),
               .unit = kDegrees,
               .error = true,
               .curves = {tracking(kRot, "rot_q", kTrue)}});
  const auto evolution = [&](int coord, const char* name, const char* fig, Unit unit) {
    Panel e{.title = fmt::format("Figure {}: {} over time", fig, name),
            .unit = unit,
            .error = false,
            .curves = {}};
    e.curves.push_back({coord, Of::desired, kDesired, true, "desired"});
    e.curves.push_back(
        {coord, Of::measured, kMeasured, false,
         coord == kTheta || coord == kX || coord == kY ? "measured (odometry)" : "measured"});
    if (truth) e.curves.push_back({coord, Of::truth, kTrue, false, "true (simulator)"});
    p.push_back(std::move(e));
  };
  const auto error = [&](int coord, const char* name, const char* fig, Unit unit) {
    Panel e{.title = fmt::format("Figure {}: error of {}", fig, name),
            .unit = unit,
            .error = true,
            .curves = {}};
    e.curves.push_back(tracking(coord, error_is, truth ? kTrue : kMeasured));
    if (truth) e.curves.push_back({coord, Of::estimation, kMeasured, false, "measured − true"});
    p.push_back(std::move(e));
  };
  evolution(kX, "x_q", "9", kMm);
  error(kX, "x_q", "10", kMm);
  evolution(kY, "y_q", "11", kMm);
  error(kY, "y_q", "12", kMm);
  evolution(kTheta, "θ_q", "13", kDegrees);
  error(kTheta, "θ_q", "14", kDegrees);
  return p;
}

// Reads the log and, if given, the truth log in step.
class Logs {
 public:
  Logs(const std::string& log, const std::string& truth)
      : log_(log, kLogColumns, "a log written by 'mmprint print --log'") {
    if (!truth.empty())
      truth_.emplace(truth, kTruthColumns, "a truth log written by 'mmprint print --truth-log'");
  }

  bool next(Sample& s) {
    std::array<double, kLogColumns.size()> l{};
    const bool more = log_.next(l);
    std::array<double, kTruthColumns.size()> t{};
    const bool more_truth = truth_ && truth_->next(t);
    if (truth_ && more != more_truth) {
      const CsvColumns& shorter = more ? *truth_ : log_;
      const CsvColumns& longer = more ? log_ : *truth_;
      throw InputError({shorter.path(), shorter.line(), 0},
                       fmt::format("ends here, while {} goes on (line {}): the two logs are "
                                   "not of the same run",
                                   longer.path(), longer.line()));
    }
    if (!more) return false;
    s.t = l[0];
    for (int c = 0; c < kCoords; ++c) {
      s.measured[c] = l[1 + c];
      s.desired[c] = l[1 + kCoords + c];
      s.truth[c] = truth_ ? t[1 + c] : 0.0;
    }
    if (truth_ && std::abs(t[0] - s.t) > 1e-6)
      throw InputError({truth_->path(), truth_->line(), 0},
                       fmt::format("t = {} s where {} has t = {} s at line {}: the rows must be "
                                   "the same control periods",
                                   t[0], log_.path(), s.t, log_.line()));
    return true;
  }

  bool have_truth() const { return truth_.has_value(); }
  std::uint64_t bytes_read() const { return log_.bytes_read(); }
  std::optional<std::uint64_t> size() const { return log_.size(); }

 private:
  CsvColumns log_;
  std::optional<CsvColumns> truth_;
};

// What the first pass learns of each curve.
struct Stats {
  Range range;
  double sum_sq = 0, max_abs = 0;
};

struct Scan {
  std::uint64_t rows = 0;
  Range t;
  std::vector<std::vector<Stats>> curves;  // [panel][curve]
};

Scan scan_logs(const PrintFigureInput& in, const std::vector<Panel>& panels) {
  Logs logs(in.log, in.truth);
  Progress progress("plot: reading", logs.size(), stderr_is_terminal());
  Scan scan;
  for (const Panel& p : panels) scan.curves.emplace_back(p.curves.size());
  Sample s;
  while (logs.next(s)) {
    scan.t.add(s.t);
    for (std::size_t i = 0; i < panels.size(); ++i)
      for (std::size_t k = 0; k < panels[i].curves.size(); ++k) {
        const double v = panels[i].curves[k].value(s, logs.have_truth());
        Stats& st = scan.curves[i][k];
        st.range.add(v);
        st.sum_sq += v * v;
        st.max_abs = std::max(st.max_abs, std::abs(v));
      }
    if (++scan.rows % kPollRows == 0) {
      progress.update_now(logs.bytes_read());
      if (interrupted()) throw Stopped{};
    }
  }
  if (scan.rows == 0) throw InputError({in.log, 0, 0}, "no data rows after the header");
  return scan;
}

std::string stats_text(const Panel& p, const Curve& c, const Stats& s, std::uint64_t rows) {
  return fmt::format("{}: rms {}, max {}", c.label,
                     figure(std::sqrt(s.sum_sq / static_cast<double>(rows)) * p.unit.from_si),
                     with_symbol(figure(s.max_abs * p.unit.from_si), p.unit));
}

struct Layout : TypeScale {
  std::vector<Box> panel;  // plot areas
};

Layout layout_for(int width, int height, std::size_t panels) {
  Layout L;
  static_cast<TypeScale&>(L) = type_scale(width, height);
  const double s = L.s;
  const double m = 14 * s, top = m + L.title + 26 * s, left_axis = 64 * s, gap_x = 36 * s;
  const double header = 2 * 17 * s + 6 * s, below = 34 * s;
  const std::size_t rows = (panels + 1) / 2;
  const double row_h = (height - top - m) / static_cast<double>(rows);
  const double col_w = (width - 2 * m - gap_x) / 2;
  for (std::size_t i = 0; i < panels; ++i) {
    const double x0 = m + static_cast<double>(i % 2) * (col_w + gap_x) + left_axis;
    const double y0 = top + static_cast<double>(i / 2) * row_h + header;
    L.panel.push_back({x0, y0, x0 + col_w - left_axis, y0 + row_h - header - below});
  }
  return L;
}

void draw_panel(Canvas& c, const Layout& L, const Box& b, const Panel& p,
                const std::vector<Stats>& stats, const std::vector<Envelope>& curves,
                const Scan& scan) {
  // Headings: the figure's title, then a legend entry (with its statistics on an error
  // panel) per curve.
  c.text({b.x0 - 56 * L.s, b.y0 - 17 * L.s - 12 * L.s},
         fmt::format("{} [{}]", p.title, p.unit.symbol), L.font, kBlack, Align::left, true);
  double x = b.x0;
  for (std::size_t k = 0; k < p.curves.size(); ++k) {
    const Curve& cv = p.curves[k];
    const std::string label =
        p.error ? stats_text(p, cv, stats[k], scan.rows) : std::string(cv.label);
    const double y = b.y0 - 10 * L.s;
    c.line({x, y - L.small / 2}, {x + 18 * L.s, y - L.small / 2},
           Pen{cv.color, 2 * L.s, cv.dashed});
    const std::string shown = fit(c, label, b.x1 - x - 24 * L.s, L.small);
    c.text({x + 24 * L.s, y}, shown, L.small, kText, Align::left);
    x += 24 * L.s + c.text_width(shown, L.small) + 18 * L.s;
  }

  Range r;
  for (const Stats& st : stats) r.add(st.range);
  double lo = r.lo * p.unit.from_si, hi = r.hi * p.unit.from_si;
  if (p.error) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  if (!(hi - lo > 1e-9)) lo -= 1, hi += 1;
  const double pad = 0.08 * (hi - lo);
  lo -= pad;
  hi += pad;
  const auto y_of = [&](double si) {
    return b.y1 - (si * p.unit.from_si - lo) / (hi - lo) * b.h();
  };

  c.rect({b.x0, b.y0}, {b.x1, b.y1}, Rgb{255, 255, 255}, std::nullopt);
  const double t0 = scan.t.lo, t1 = scan.t.hi > scan.t.lo ? scan.t.hi : scan.t.lo + 1;
  draw_time_grid(c, b, t0, t1, nice_step(t1 - t0, b.w() / (85 * L.s)), L.s, L.small, true);
  draw_value_grid(c, b, lo, hi, L.s, L.small);
  if (p.error) c.line({b.x0, y_of(0)}, {b.x1, y_of(0)}, Pen{kZero, 1});
  // The desired curve last, dashed over the others: where they meet, both stay visible.
  for (std::size_t k = p.curves.size(); k-- > 0;) {
    if (p.curves[k].dashed) continue;
    draw_envelope(c, b, curves[k].bins(), y_of, Pen{p.curves[k].color, 1.3 * L.s});
  }
  for (std::size_t k = 0; k < p.curves.size(); ++k)
    if (p.curves[k].dashed)
      draw_envelope(c, b, curves[k].bins(), y_of, Pen{p.curves[k].color, 1.2 * L.s, true});
  c.rect({b.x0, b.y0}, {b.x1, b.y1}, std::nullopt, Pen{kFrame, 1});
}

}  // namespace

void draw_print_figure(const PrintFigureInput& in, Canvas& c) {
  const std::vector<Panel> panels = panels_for(!in.truth.empty());
  const Scan scan = scan_logs(in, panels);
  const Layout L = layout_for(c.width(), c.height(), panels.size());

  const std::string title = fmt::format(
      "mmprint plot: {}{}", std::filesystem::path(in.log).filename().string(),
      in.truth.empty()
          ? std::string()
          : fmt::format(" with {}", std::filesystem::path(in.truth).filename().string()));
  c.text({14 * L.s, 14 * L.s + L.title}, fit(c, title, c.width() * 0.6, L.title, true), L.title,
         kBlack, Align::left, true);
  c.text(
      {c.width() - 14 * L.s, 14 * L.s + L.title},
      fmt::format("{}, {}", counted(scan.rows, "period"), format_duration(scan.t.hi - scan.t.lo)),
      L.font, kGrey, Align::right);

  std::vector<std::vector<Envelope>> env;
  for (std::size_t i = 0; i < panels.size(); ++i)
    env.emplace_back(panels[i].curves.size(),
                     Envelope(static_cast<int>(std::lround(L.panel[i].w())), scan.t.lo, scan.t.hi));
  Logs logs(in.log, in.truth);
  Progress progress("plot: drawing", logs.size(), stderr_is_terminal());
  Sample s;
  std::uint64_t rows = 0;
  while (logs.next(s)) {
    for (std::size_t i = 0; i < panels.size(); ++i)
      for (std::size_t k = 0; k < panels[i].curves.size(); ++k)
        env[i][k].add(rows, s.t, panels[i].curves[k].value(s, logs.have_truth()));
    if (++rows % kPollRows == 0) {
      progress.update_now(logs.bytes_read());
      if (interrupted()) throw Stopped{};
    }
  }
  if (rows != scan.rows) throw InputError({in.log, 0, 0}, "the file changed while it was read");
  progress.clear();
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(c, L, L.panel[i], panels[i], scan.curves[i], env[i], scan);
  c.finish();

  fmt::print("{}: {}x{} px from {} over {}\n", in.output, c.width(), c.height(),
             counted(scan.rows, "period"), format_duration(scan.t.hi - scan.t.lo));
  const char* error_kind = in.truth.empty() ? "measured - desired" : "true - desired";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    if (!panels[i].error) continue;
    for (std::size_t k = 0; k < panels[i].curves.size(); ++k) {
      const Panel& p = panels[i];
      const Curve& cv = p.curves[k];
      const Stats& st = scan.curves[i][k];
      fmt::print("  {:<8} {:<19} rms {:>6}, max |e| {:>6} {}\n", kCoordName[cv.coord],
                 cv.of == Of::estimation ? "measured - true" : error_kind,
                 figure(std::sqrt(st.sum_sq / static_cast<double>(scan.rows)) * p.unit.from_si),
                 figure(st.max_abs * p.unit.from_si), p.unit.name);
    }
  }
}

bool is_print_log(const std::string& csv) { return CsvColumns::has_column(csv, "x_qd"); }

}  // namespace mmprint::plot
