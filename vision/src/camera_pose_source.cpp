#include "mmprint/vision/camera_pose_source.hpp"

#include <fmt/format.h>

namespace mmprint::vision {

CameraPoseSource::CameraPoseSource(const VisionConfig& config, std::unique_ptr<FrameSource> frames)
    : localiser_(config), frames_(std::move(frames)) {}

void CameraPoseSource::poll(double now, const Eigen::Vector3d& estimate,
                            std::vector<TimedPose>& out) {
  FramePair pair;
  while (frames_->next(now, pair)) {
    const auto start = std::chrono::steady_clock::now();
    PairReport report;
    const std::optional<PoseFix> fix = localiser_.locate(pair.left, pair.right, estimate, &report);
    busy_ += std::chrono::steady_clock::now() - start;
    ++pairs_;
    if (fix) {
      ++poses_;
      rejected_ += static_cast<std::uint64_t>(fix->rejected);
      targets_ += fix->targets.size();
      out.push_back({pair.exposure, fix->pose, fix->covariance});
    } else {
      last_why_ = report.why;
    }
    if (observer_) observer_(pair, report, fix);
  }
}

std::string CameraPoseSource::summary() const {
  if (pairs_ == 0) return "no frame pair arrived";
  const double ms =
      std::chrono::duration<double, std::milli>(busy_).count() / static_cast<double>(pairs_);
  std::string s = fmt::format(
      "{} poses from {} frame pairs ({:.1f} targets a pose, {} outliers "
      "dropped), {:.2f} ms a pair",
      poses_, pairs_, poses_ ? static_cast<double>(targets_) / static_cast<double>(poses_) : 0.0,
      rejected_, ms);
  if (poses_ < pairs_ && !last_why_.empty()) s += fmt::format("; last miss: {}", last_why_);
  return s;
}

}  // namespace mmprint::vision
