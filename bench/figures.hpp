// The figures a program produces for README.md and docs/, each beside its target, which sits
// within 25 % of the figure measured when the target was set: a figure that drifts further is
// a change someone has to look at (ctest's `figures` label runs these programs; each exits 1
// when one misses).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

namespace mmprint::bench {

class Figures {
 public:
  // The figure must not exceed `most` (an error, a time, a load).
  void at_most(std::string what, double value, double most, std::string unit) {
    rows_.push_back({std::move(what), value, most, Kind::at_most, std::move(unit)});
  }
  // The figure must reach `least` (a speed, a margin).
  void at_least(std::string what, double value, double least, std::string unit) {
    rows_.push_back({std::move(what), value, least, Kind::at_least, std::move(unit)});
  }
  // The figure as quoted (README.md, docs/): within 25 % of it either way, so that a figure
  // that has moved — worse or better — is quoted anew.
  void near(std::string what, double value, double quoted, std::string unit) {
    rows_.push_back({std::move(what), value, quoted, Kind::near, std::move(unit)});
  }
  // Prints the table; true when every figure met its target.
  bool report() const {
    bool ok = true;
    fmt::print("{:<64} {:>10} {:>12}\n", "figure", "measured", "target");
    for (const Row& r : rows_) {
      const bool met = r.kind == Kind::at_most    ? r.value <= r.target
                       : r.kind == Kind::at_least ? r.value >= r.target
                                                  : std::abs(r.value - r.target) <= 0.25 * r.target;
      ok = ok && met;
      fmt::print("{:<64} {:>10.3f} {:>2} {:>8.3f} {}{}\n", r.what, r.value,
                 r.kind == Kind::at_most    ? "≤"
                 : r.kind == Kind::at_least ? "≥"
                                            : "≈",
                 r.target, r.unit, met ? "" : "   MISSED");
    }
    fmt::print("targets: {}\n", ok ? "met" : "NOT met");
    return ok;
  }

 private:
  enum class Kind { at_most, at_least, near };
  struct Row {
    std::string what;
    double value, target;
    Kind kind;
    std::string unit;
  };
  std::vector<Row> rows_;
};

}  // namespace mmprint::bench
