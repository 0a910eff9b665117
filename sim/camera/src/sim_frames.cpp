#include "mmprint/sim_camera/sim_frames.hpp"

#include <fmt/format.h>

#include "mmprint/core/error.hpp"

namespace mmprint::sim {

SimFrames::SimFrames(const Config& c, std::function<Eigen::Vector3d()> truth, bool regions_only)
    : renderer_(c),
      faults_(c.sim),
      expect_(c.vision),
      regions_only_(regions_only),
      gate_(c.vision.match_gate),
      truth_(std::move(truth)),
      period_(1.0 / c.sim.camera.fps),
      latency_(c.sim.camera.latency),
      host_latency_(c.vision.latency) {
  // The frames go to the host's code as they are: of the size its calibration is for.
  const VisionConfig seen = true_cameras(c);
  if (seen.left.resolution[0] != c.vision.left.resolution[0] ||
      seen.left.resolution[1] != c.vision.left.resolution[1] ||
      seen.right.resolution[0] != c.vision.right.resolution[0] ||
      seen.right.resolution[1] != c.vision.right.resolution[1])
    throw ConfigError({}, "sim.camera.resolution",
                      fmt::format("{} x {} frames, where the cameras are calibrated for {} x {} "
                                  "(vision.cameras.*.resolution): the host would take them for "
                                  "another camera's",
                                  seen.left.resolution[0], seen.left.resolution[1],
                                  c.vision.left.resolution[0], c.vision.left.resolution[1]));
}

bool SimFrames::next(double now, vision::FramePair& out) {
  // Called once a control period: a frame due by now is exposed now (at the period's edge).
  if (now + 1e-9 >= next_exposure_) {
    InFlight f;
    f.arrival = now + latency_;
    const Eigen::Vector3d pose = truth_();
    if (regions_only_) {
      // Around each target in view, as far as a search from an estimate within the gate reads.
      std::vector<cv::Rect> left, right;
      for (const auto& e : expect_.expect(pose)) {
        const double half = 2 * gate_ + 1.6 * e.radius + 8;
        const auto box = [half](cv::Point2d c) {
          return cv::Rect(static_cast<int>(c.x - half), static_cast<int>(c.y - half),
                          static_cast<int>(2 * half), static_cast<int>(2 * half));
        };
        left.push_back(box(e.left));
        right.push_back(box(e.right));
      }
      renderer_.render(0, pose, frame_, f.pair.left, left);
      renderer_.render(1, pose, frame_, f.pair.right, right);
    } else {
      renderer_.render(0, pose, frame_, f.pair.left);
      renderer_.render(1, pose, frame_, f.pair.right);
    }
    if (faults_.blackout(now)) {  // sim.faults: the lenses covered, the light gone
      f.pair.left.setTo(cv::Scalar(0));
      f.pair.right.setTo(cv::Scalar(0));
    }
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
                                                           std::function<Eigen::Vector3d()> truth,
                                                           bool regions_only) {
  auto frames = std::make_unique<SimFrames>(config, std::move(truth), regions_only);
  return std::make_unique<vision::CameraPoseSource>(config.vision, std::move(frames));
}

}  // namespace mmprint::sim
