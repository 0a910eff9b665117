#include "mmprint/plot/kit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mmprint/plot/console.hpp"

namespace mmprint::plot {

double nice_step(double span, double count) {
  const double raw = span / std::max(count, 1.0);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> out;
  // Bounded: far from zero, k + 1 == k once lo / step passes 2^53.
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step && out.size() < 200;
       ++k)
    out.push_back(k * step);
  return out;
}

std::string minus_sign(std::string number) {
  if (number.starts_with('-')) number.replace(0, 1, "−");
  return number;
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < step * 1e-6) v = 0;
  return minus_sign(fmt::format("{:.{}f}", v, decimals));
}

std::string figure(double v) {
  const double a = std::abs(v);
  if (a < 5e-13) return "0";
  if (a >= 1e6 || a < 1e-3) return fmt::format("{:.3g}", v);
  if (a >= 100) return fmt::format("{:.0f}", v);
  if (a >= 10) return fmt::format("{:.1f}", v);
  if (a >= 1) return fmt::format("{:.2f}", v);
  return fmt::format("{:.3f}", v);
}

std::string range_text(double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 1e-12 * std::max(1.0, std::abs(lo)))) return minus_sign(figure(lo));
  const int decimals = std::clamp(2 - static_cast<int>(std::floor(std::log10(span))), 0, 6);
  const auto one = [decimals](double v) {
    std::string t = fmt::format("{:.{}f}", v, decimals);
    if (t.starts_with('-') && t.find_first_not_of("-0.") == std::string::npos) t.erase(0, 1);
    return minus_sign(t);
  };
  return fmt::format("{} … {}", one(lo), one(hi));
}

std::string counted(std::uint64_t n, const char* noun) {
  return fmt::format("{} {}{}", format_count(n), noun, n == 1 ? "" : "s");
}

std::string fit(Canvas& c, std::string s, double width, double size, bool bold) {
  if (c.text_width(s, size, bold) <= width) return s;
  constexpr std::string_view kEllipsis = "…";
  while (!s.empty() && c.text_width(s + std::string(kEllipsis), size, bold) > width) {
    // A whole character at a time: UTF-8's continuation bytes are 10xxxxxx.
    while (s.size() > 1 && (static_cast<unsigned char>(s.back()) & 0xC0) == 0x80) s.pop_back();
    s.pop_back();
  }
  return s + std::string(kEllipsis);
}

TypeScale type_scale(int width, int height) {
  TypeScale t;
  t.s = std::clamp(std::min(width / 1600.0, height / 1200.0), 0.5, 4.0);
  t.title = 15 * t.s;
  t.font = 11 * t.s;
  t.small = 10 * t.s;
  return t;
}

void draw_time_grid(Canvas& c, const Box& b, double t0, double t1, double t_step, double s,
                    double small, bool labels) {
  const Pen grid{kGrid, 1};
  for (const double t : ticks(t0, t1, t_step)) {
    const double x = b.x0 + (t - t0) / (t1 - t0) * b.w();
    c.line({x, b.y0}, {x, b.y1}, grid);
    if (labels) {
      c.line({x, b.y1}, {x, b.y1 + 4 * s}, Pen{kFrame, 1});
      c.text({x, b.y1 + 6 * s + small}, tick_label(t, t_step), small, kText, Align::center);
    }
  }
  if (labels) c.text({b.x1, b.y1 + 12 * s + 2 * small}, "t [s]", small, kText, Align::right);
}

void draw_value_grid(Canvas& c, const Box& b, double lo, double hi, double s, double small) {
  const Pen grid{kGrid, 1};
  const double step = nice_step(hi - lo, std::clamp(b.h() / (28 * s), 2.0, 6.0));
  for (const double v : ticks(lo, hi, step)) {
    const double y = b.y1 - (v - lo) / (hi - lo) * b.h();
    c.line({b.x0, y}, {b.x1, y}, grid);
    c.line({b.x0 - 4 * s, y}, {b.x0, y}, Pen{kFrame, 1});
    c.text({b.x0 - 7 * s, y + small / 2}, tick_label(v, step), small, kText, Align::right);
  }
}

void Envelope::add(std::uint64_t index, double t, double v) {
  const double f = (t - t0_) / (t1_ - t0_);
  const int columns = static_cast<int>(bins_.size());
  Bin& b =
      bins_[static_cast<std::size_t>(std::clamp(static_cast<int>(f * columns), 0, columns - 1))];
  if (!b.used) {
    b = Bin{v, v, v, v, index, index, true};
    return;
  }
  b.last = v;
  if (v < b.min) b.min = v, b.min_at = index;
  if (v > b.max) b.max = v, b.max_at = index;
}

}  // namespace mmprint::plot
