// An absolute measurement of the platform's pose (the cameras'), as the state estimate takes
// it: behind an interface so that what needs no camera links no image library.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mmprint {

struct TimedPose {
  double time = 0;  // [s] when it was true (a frame's exposure), in the device's clock
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // [m, m, rad] x_q, y_q, θ_q
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // Called every control period at device time `now` with the current estimate (for the
  // search): appends the poses measured since the last call.
  virtual void poll(double now, const Eigen::Vector3d& estimate, std::vector<TimedPose>& out) = 0;
  // A line for the print's summary.
  virtual std::string summary() const { return {}; }
};

}  // namespace mmprint
