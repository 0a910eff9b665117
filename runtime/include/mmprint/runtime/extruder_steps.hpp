// The print head's extruder over the link: the steps of each command, from where the plan's E
// should be when the next command comes — integers, so the bridge's steps follow E to the
// step, whatever the commands' timing.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mmprint::runtime {

class ExtruderSteps {
 public:
  // `steps_per_m`: print_head.extruder_steps; `e_start`: [m] of filament at the start.
  ExtruderSteps(double steps_per_m, double e_start)
      : per_m_(steps_per_m), sent_(std::llround(e_start * steps_per_m)) {}
  // The steps that bring the extruder to `e_next` [m] by the next command.
  std::int16_t to(double e_next) {
    const std::int64_t steps =
        std::clamp<std::int64_t>(std::llround(e_next * per_m_) - sent_, -32767, 32767);
    sent_ += steps;
    return static_cast<std::int16_t>(steps);
  }

 private:
  double per_m_;
  std::int64_t sent_;  // [steps]
};

}  // namespace mmprint::runtime
