#include "mmprint/sim/faults.hpp"

#include <algorithm>
#include <limits>

namespace mmprint::sim {

namespace {
int motor_index(const std::string& name) {
  static const char* const kNames[kFaultMotors] = {"left_wheel", "right_wheel", "rot", "z", "r"};
  for (int i = 0; i < kFaultMotors; ++i)
    if (name == kNames[i]) return i;
  return -1;  // the configuration's reader allows only those
}
}  // namespace

Faults::Faults(const SimConfig& c) {
  constexpr double kForever = std::numeric_limits<double>::infinity();
  for (const ConfigRecord& r : c.faults) {
    const double at = r.number("at"), lasts = r.number("for");
    if (r.kind == "slip") {
      slip_.push_back({at, at + lasts, r.name("wheel") == "right" ? 1 : 0, r.number("fraction")});
    } else if (r.kind == "stall") {
      stall_.push_back({at, at + lasts, motor_index(r.name("motor")), 1});
    } else if (r.kind == "encoder_dead") {
      dead_.push_back({at, lasts > 0 ? at + lasts : kForever, motor_index(r.name("motor")), 1});
    } else if (r.kind == "camera_blackout") {
      blackout_.push_back({at, at + lasts, -1, 1});
    } else if (r.kind == "bump") {
      bump_.push_back({at, Eigen::Vector3d(r.number("dx"), r.number("dy"), r.number("dtheta"))});
    }
  }
}

bool Faults::active(const std::vector<Span>& spans, int which, double t) {
  return std::any_of(spans.begin(), spans.end(),
                     [&](const Span& s) { return s.which == which && t >= s.from && t < s.to; });
}

double Faults::slip(int wheel, double t) const {
  double lost = 0;
  for (const Span& s : slip_)
    if (s.which == wheel && t >= s.from && t < s.to) lost = std::max(lost, s.fraction);
  return lost;
}

bool Faults::stalled(int motor, double t) const { return active(stall_, motor, t); }
bool Faults::encoder_dead(int motor, double t) const { return active(dead_, motor, t); }
bool Faults::blackout(double t) const { return active(blackout_, -1, t); }

Eigen::Vector3d Faults::bumps(double t0, double t1) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Push& p : bump_)
    if (p.at > t0 && p.at <= t1) sum += p.by;
  return sum;
}

}  // namespace mmprint::sim
