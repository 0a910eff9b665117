#include "mmprint/vision/camera_pose_source.hpp"

#include <fmt/format.h>

namespace mmprint::vision {

namespace {
// The search's gate follows the prediction's error as the pairs show it: three times the
// farthest a target lay from where it was expected, and 2 px for what the platform moves
// between a pair's exposure and the estimate it is searched from; at most vision.match_gate,
// which a pair that gives no pose opens again (acquisition, a bump, the light back on). Where
// the prediction is good the windows read (and, with the simulator, rendered) shrink: on the
// cube the gate averages 2.3 px (the print's summary), a pair's windows 41 000 pixels where
// the 20-px gate's were 86 000 (measured with windows of 1.6 r; docs/performance.md).
constexpr double kGateFactor = 3.0, kGateMargin = 2.0;
}  // namespace

CameraPoseSource::CameraPoseSource(const VisionConfig& config, std::unique_ptr<FrameSource> frames)
    : localiser_(config), frames_(std::move(frames)), gate_(localiser_.match_gate()) {}

void CameraPoseSource::poll(double now, const Eigen::Vector3d& estimate,
                            std::vector<TimedPose>& out) {
  FramePair& pair = pair_;
  // The targets the estimate puts in view, once for this poll's pairs: what the search reads,
  // and what the source is told it will read.
  std::optional<std::vector<StereoLocaliser::Expected>> expected;
  const auto expect = [&]() -> const std::vector<StereoLocaliser::Expected>& {
    if (!expected) {
      const auto start = std::chrono::steady_clock::now();
      expected = localiser_.expect(estimate);
      busy_ += std::chrono::steady_clock::now() - start;
    }
    return *expected;
  };
  const FrameSource::Windows windows = [&] { return localiser_.search_windows(expect(), gate_); };
  while (frames_->next(now, pair, windows)) {
    expect();
    const auto start = std::chrono::steady_clock::now();
    PairReport report;
    const std::optional<PoseFix> fix =
        localiser_.locate(pair.left, pair.right, estimate, *expected, gate_, &report, &lanes_);
    busy_ += std::chrono::steady_clock::now() - start;
    ++pairs_;
    gate_sum_ += gate_;
    gate_ = fix ? std::min(localiser_.match_gate(), kGateMargin + kGateFactor * report.offset)
                : localiser_.match_gate();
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
      "dropped), searched within {:.1f} px on average, {:.2f} ms a pair",
      poses_, pairs_, poses_ ? static_cast<double>(targets_) / static_cast<double>(poses_) : 0.0,
      rejected_, gate_sum_ / static_cast<double>(pairs_), ms);
  if (poses_ < pairs_ && !last_why_.empty()) s += fmt::format("; last miss: {}", last_why_);
  return s;
}

}  // namespace mmprint::vision
