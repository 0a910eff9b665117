// The simulated cameras as a frame source: every 1/sim.camera.fps both cameras expose at the
// true pose; the pair arrives sim.camera.latency later. The host sees only the arrival: it
// stamps the exposure as arrival − vision.latency, as it must with real cameras (set the two
// apart to see what a wrong latency costs).
#pragma once

#include <deque>
#include <functional>

#include "mmprint/core/side_by_side.hpp"
#include "mmprint/sim/faults.hpp"
#include "mmprint/sim_camera/camera_renderer.hpp"
#include "mmprint/vision/camera_pose_source.hpp"

namespace mmprint::sim {

class SimFrames : public vision::FrameSource {
 public:
  // `truth`: the platform's true pose (x_q, y_q, θ_q) now, in the simulator's clock `now`.
  // `regions_only` (for --fast): only what the search reads is rendered, the rest of each
  // frame left the bare wall. With the search's windows (the three-argument next), a pair is
  // rendered when it arrives, from the pose and the noise of its exposure, in those windows
  // alone; without, around where the targets truly are, as far as a search from an estimate
  // within vision.match_gate reads.
  SimFrames(const Config& config, std::function<Eigen::Vector3d()> truth,
            bool regions_only = false);
  bool next(double now, vision::FramePair& out) override;
  bool next(double now, vision::FramePair& out, const Windows& windows) override;

 private:
  struct InFlight {
    double arrival;
    std::uint64_t frame;
    bool dark;              // sim.faults: the lenses covered, the light gone
    Eigen::Vector3d truth;  // the pose of the exposure
  };
  void expose(double now);
  void render(const InFlight& f, const Windows* windows, vision::FramePair& out);
  CameraRenderer renderer_;
  Faults faults_;                   // sim.faults: the blackouts
  vision::StereoLocaliser expect_;  // where the targets are, for the regions
  bool regions_only_;
  double gate_;
  std::function<Eigen::Vector3d()> truth_;
  double period_, latency_, host_latency_;
  double next_exposure_ = 0;
  std::uint64_t frame_ = 0;
  std::deque<InFlight> in_flight_;
  struct Rendered {
    const std::uint8_t* data = nullptr;  // the image's buffer
    std::vector<cv::Rect> regions;       // what differs there from the bare wall
  };
  Rendered last_[2];
  SideBySide& lanes_ = SideBySide::shared();  // the two cameras rendered at once
};

}  // namespace mmprint::sim

namespace mmprint::sim {
// The simulated robot's cameras as the print's pose source; `truth`: the platform's true pose
// (x_q, y_q, θ_q) now.
std::unique_ptr<vision::CameraPoseSource> make_sim_cameras(const Config& config,
                                                           std::function<Eigen::Vector3d()> truth,
                                                           bool regions_only = false);
}  // namespace mmprint::sim
