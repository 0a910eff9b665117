// The faults sim.faults schedules on the simulated robot: each at its time of the job (the
// plant's clock, from the start of the simulation), for its duration — what a real robot meets
// and the host must survive or stop for (docs/safety.md):
//   slip             a wheel's ground motion loses `fraction` of its rim's (a wet patch, a cable)
//   stall            a motor's shaft jammed: it turns no more, its current climbs to the stall
//   encoder_dead     a motor's encoder counts no more (its count frozen; the board's regulator,
//                    which measures its speed from it, then drives it harder); `for` 0: the rest
//                    of the run
//   camera_blackout  both cameras' frames black (covered, the light gone)
//   bump             the platform pushed by (dx, dy) [m, world] and dθ [rad] at once
// The schedule is fixed by the configuration alone: a run with faults is as deterministic as
// one without, for a given sim.seed.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mmprint/core/config.hpp"

namespace mmprint::sim {

// The motors in the bridge's order (drivers::Motor): the wheels, then rot, z, r.
inline constexpr int kFaultMotors = 5;

class Faults {
 public:
  Faults() = default;
  explicit Faults(const SimConfig& config);

  bool empty() const {
    return slip_.empty() && stall_.empty() && dead_.empty() && blackout_.empty() && bump_.empty();
  }
  double slip(int wheel, double t) const;  // [1] the share of its motion lost at t (0: none)
  bool stalled(int motor, double t) const;
  bool encoder_dead(int motor, double t) const;
  bool blackout(double t) const;
  // The pushes of the bumps in (t0, t1], summed: dx, dy [m], dθ [rad].
  Eigen::Vector3d bumps(double t0, double t1) const;

 private:
  struct Span {
    double from, to;  // [s] active in [from, to)
    int which;        // the wheel or motor (−1: both cameras)
    double fraction;
  };
  struct Push {
    double at;
    Eigen::Vector3d by;
  };
  static bool active(const std::vector<Span>& spans, int which, double t);
  std::vector<Span> slip_, stall_, dead_, blackout_;
  std::vector<Push> bump_;
};

}  // namespace mmprint::sim
