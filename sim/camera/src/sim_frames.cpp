#include "mmprint/sim_camera/sim_frames.hpp"

#include <fmt/format.h>

#include "mmprint/core/error.hpp"
#include "mmprint/vision/disc_detector.hpp"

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

void SimFrames::expose(double now) {
  // Called once a control period: a frame due by now is exposed now (at the period's edge).
  if (now + 1e-9 < next_exposure_) return;
  InFlight f;
  f.arrival = now + latency_;
  f.frame = frame_++;
  f.dark = faults_.blackout(now);
  f.truth = truth_();
  in_flight_.push_back(std::move(f));
  next_exposure_ += period_;
  if (next_exposure_ < now) next_exposure_ = now + period_;  // fell behind: no burst
}

void SimFrames::render(const InFlight& f, const Windows* windows, vision::FramePair& out) {
  const Eigen::Vector3d& pose = f.truth;
  cv::Mat* image[2] = {&out.left, &out.right};
  if (!regions_only_) {
    lanes_.run([&](int k) { renderer_.render(k, pose, f.frame, *image[k]); });
  } else {
    vision::SearchWindows w;
    if (windows && *windows) {
      w = (*windows)();
    } else {
      // Around each target in view, as far as a search from an estimate within the gate
      // reads: its window, around a place up to the gate from the truth.
      for (const auto& e : expect_.expect(pose)) {
        w.left.push_back(
            vision::search_window(e.left, e.radius, 2 * gate_, expect_.rig().left().size));
        w.right.push_back(
            vision::search_window(e.right, e.radius, 2 * gate_, expect_.rig().right().size));
      }
    }
    lanes_.run([&](int k) {  // each camera's image on a core of its own
      std::vector<cv::Rect>& regions = k == 0 ? w.left : w.right;
      // The image this source rendered last: the bare wall but for its regions then.
      const bool ours = image[k]->data && image[k]->data == last_[k].data;
      renderer_.render(k, pose, f.frame, *image[k], regions, ours ? &last_[k].regions : nullptr);
      last_[k] = {image[k]->data, std::move(regions)};
    });
  }
  if (f.dark) {
    for (int k = 0; k < 2; ++k) {
      image[k]->setTo(cv::Scalar(0));
      last_[k] = {};
    }
  }
}

bool SimFrames::next(double now, vision::FramePair& out) { return next(now, out, Windows()); }

bool SimFrames::next(double now, vision::FramePair& out, const Windows& windows) {
  expose(now);
  if (in_flight_.empty() || in_flight_.front().arrival > now + 1e-9) return false;
  const InFlight& f = in_flight_.front();
  // The scene stands still: the pair rendered now from its exposure's pose and noise is the
  // one exposed then. Into `out`'s own buffers, when they are its alone and of the size: a
  // fresh 300-kB frame a pair cost the print a fifth of its time in page faults.
  for (cv::Mat* m : {&out.left, &out.right})
    if (m->u && m->u->refcount > 1) m->release();
  render(f, &windows, out);
  out.truth = f.truth;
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
