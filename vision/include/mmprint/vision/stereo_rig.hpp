// The platform's stereo pair: each camera's calibration (OpenCV's pinhole model with its
// lens distortion) and pose on the platform, and the pair's rectification (cv::stereoRectify),
// after which a target's two images lie on one row and its depth is the thesis' eq. 18,
//   Z = f·b / (x1 − x2),   X = (x1 − cx)·Z / f (eq. 20),   Y = (y − cy)·Z / f,
// in the rectified left camera's frame (f, cx, cy, b: the rectified focal length, principal
// point and baseline).
//
// Frames: the platform's has x forward, y left, z up, its origin at the wheel axis' centre on
// the floor; a camera's is OpenCV's (x right, y down, z along the optical axis).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "mmprint/core/config.hpp"

namespace mmprint::vision {

// The camera's axes in the platform frame (the columns x, y, z of the rotation) for an optical
// axis at `yaw` (from x towards y) and `pitch` (downwards), turned by `roll` about the optical
// axis (roll > 0: the image's x axis turns towards its y axis — the picture turns clockwise).
// Without roll the image's x axis is level.
Eigen::Matrix3d camera_axes(double yaw, double pitch, double roll = 0);
// The inverse: (yaw, pitch, roll) of a camera's axes.
Eigen::Vector3d axes_angles(const Eigen::Matrix3d& axes);

struct CameraModel {
  cv::Matx33d k;            // intrinsics
  cv::Vec<double, 5> dist;  // k1, k2, p1, p2, k3
  cv::Size size;
  Eigen::Matrix3d axes;    // camera → platform rotation
  Eigen::Vector3d centre;  // [m] optical centre in the platform frame

  static CameraModel from_config(const CameraConfig& config);
  // A platform-frame point in the camera's frame.
  Eigen::Vector3d to_camera(const Eigen::Vector3d& p) const {
    return axes.transpose() * (p - centre);
  }
  // Projects camera-frame points through the lens (distortion included) to pixels.
  void project(const std::vector<cv::Point3d>& camera_points,
               std::vector<cv::Point2d>& pixels) const;
};

class StereoRig {
 public:
  explicit StereoRig(const VisionConfig& config);

  const CameraModel& left() const { return left_; }
  const CameraModel& right() const { return right_; }
  double focal() const { return f_; }     // [px] rectified
  double baseline() const { return b_; }  // [m] signed: > 0 when the right camera is right
  cv::Point2d principal() const { return {cx_, cy_}; }

  // Raw (distorted) pixels of each camera to rectified pixels.
  void rectify_left(const std::vector<cv::Point2d>& raw, std::vector<cv::Point2d>& out) const;
  void rectify_right(const std::vector<cv::Point2d>& raw, std::vector<cv::Point2d>& out) const;

  // A platform-frame point's rectified pixels in both images (false behind the cameras).
  bool project_rectified(const Eigen::Vector3d& p, cv::Point2d& left, cv::Point2d& right) const;

  // Eq. 18 and 20 from the rectified left (x1, y1) and right (x2, y2) centroids: the point in
  // the platform frame, and its covariance for centroids of standard deviation sigma [px].
  // Returns false for a disparity not of the baseline's sign (a point at or beyond infinity).
  bool triangulate(const cv::Point2d& left, const cv::Point2d& right, double sigma,
                   Eigen::Vector3d& point, Eigen::Matrix3d& covariance) const;

  // The rectified left camera's frame: its rotation into the platform frame and its origin.
  const Eigen::Matrix3d& rectified_axes() const { return rect_axes_; }

 private:
  CameraModel left_, right_;
  cv::Matx33d r1_, r2_;
  cv::Matx34d p1_, p2_;
  double f_ = 0, cx_ = 0, cy_ = 0, b_ = 0;
  Eigen::Matrix3d rect_axes_;  // rectified left camera → platform
};

}  // namespace mmprint::vision
