// The cameras as a pose source for the state estimate: pairs of frames, as they arrive, through
// the localiser (stereo_pose.hpp). The frames come from a FrameSource — the simulator's
// renderer in process, or the cameras through cv::VideoCapture — so that the pipeline from a
// pair to a pose is one code path for both.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "mmprint/core/pose_source.hpp"
#include "mmprint/vision/stereo_pose.hpp"

namespace mmprint::vision {

struct FramePair {
  double exposure = 0;  // [s] device clock: the arrival less vision.latency
  cv::Mat left, right;  // 8-bit grey
  // The true pose at the exposure, when the frames are simulated (for the figures).
  std::optional<Eigen::Vector3d> truth;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next pair that has arrived by device time `now` (false: none yet). A source may
  // reuse `out`'s images' buffers where nothing else holds them.
  virtual bool next(double now, FramePair& out) = 0;
  // The same, told where the pair will be read: `windows()` (worked out only when called)
  // gives the search's windows in each image. A source that can expose or deliver part of a
  // frame — a sensor's region of interest, the simulator's --fast renderer — may leave the
  // rest of it blank; by default, the whole pair.
  using Windows = std::function<SearchWindows()>;
  virtual bool next(double now, FramePair& out, const Windows& windows) {
    (void)windows;
    return next(now, out);
  }
};

class CameraPoseSource : public PoseSource {
 public:
  CameraPoseSource(const VisionConfig& config, std::unique_ptr<FrameSource> frames);

  void poll(double now, const Eigen::Vector3d& estimate, std::vector<TimedPose>& out) override;
  std::string summary() const override;

  // Called for every pair with what it gave (the figures' hook).
  using Observer =
      std::function<void(const FramePair&, const PairReport&, const std::optional<PoseFix>&)>;
  void observe(Observer o) { observer_ = std::move(o); }

  const StereoLocaliser& localiser() const { return localiser_; }
  std::uint64_t pairs() const { return pairs_; }
  std::uint64_t poses() const { return poses_; }
  double gate() const { return gate_; }  // [px] the next pair's search gate

 private:
  StereoLocaliser localiser_;
  std::unique_ptr<FrameSource> frames_;
  FramePair pair_;                            // kept: a source may reuse its buffers
  SideBySide& lanes_ = SideBySide::shared();  // the two images searched at once
  double gate_;                               // [px] the next search's (camera_pose_source.cpp)
  double gate_sum_ = 0;
  Observer observer_;
  std::uint64_t pairs_ = 0, poses_ = 0, rejected_ = 0, targets_ = 0;
  std::chrono::steady_clock::duration busy_{};
  std::string last_why_;
};

}  // namespace mmprint::vision
