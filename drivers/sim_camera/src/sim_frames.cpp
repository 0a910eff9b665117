#include "mmprint/sim/sim_frames.hpp"

namespace mmprint::sim {

SimFrames::SimFrames(const Config& c, std::function<Eigen::Vector3d()> truth)
    : renderer_(c),
      truth_(std::move(truth)),
      period_(1.0 / c.sim.camera.fps),
      latency_(c.sim.camera.latency),
      host_latency_(c.vision.latency) {}

bool SimFrames::next(double now, vision::FramePair& out) {
  // Called once a control period: a frame due by now is exposed now (at the period's edge).
  if (now + 1e-9 >= next_exposure_) {
    InFlight f;
    f.arrival = now + latency_;
    const Eigen::Vector3d pose = truth_();
    renderer_.render(0, pose, frame_, f.pair.left);
    renderer_.render(1, pose, frame_, f.pair.right);
    f.pair.truth = pose;
    ++frame_;
    in_flight_.push_back(std::move(f));
    next_exposure_ += period_;
    if (next_exposure_ < now) next_exposure_ = now + period_;  // fell behind: no burst
  }
  if (in_flight_.empty() || in_flight_.front().arrival > now + 1e-9) return false;
  out = std::move(in_flight_.front().pair);
  // What the host knows: the arrival (now) and its configured latency.
  out.exposure = now - host_latency_;
  in_flight_.pop_front();
  return true;
}

}  // namespace mmprint::sim

#include "mmprint/sim/robot.hpp"

namespace mmprint::sim {

std::unique_ptr<vision::CameraPoseSource> make_sim_cameras(const Config& config,
                                                           const Robot& truth) {
  auto frames = std::make_unique<SimFrames>(config, [&truth] {
    const TrueQ& q = truth.q();
    return Eigen::Vector3d(q[0], q[1], q[2]);
  });
  return std::make_unique<vision::CameraPoseSource>(config.vision, std::move(frames));
}

}  // namespace mmprint::sim
