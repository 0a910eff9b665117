#include "mmprint/vision/stereo_rig.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "mmprint/core/error.hpp"

namespace mmprint::vision {

Eigen::Matrix3d camera_axes(double yaw, double pitch, double roll) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const Eigen::Vector3d z(cp * cy, cp * sy, -sp);  // the optical axis
  const Eigen::Vector3d x(sy, -cy, 0);             // image right: level, to the axis' right
  const Eigen::Vector3d y = z.cross(x);            // image down
  const double cr = std::cos(roll), sr = std::sin(roll);
  Eigen::Matrix3d r;
  r.col(0) = cr * x + sr * y;
  r.col(1) = -sr * x + cr * y;
  r.col(2) = z;
  return r;
}

Eigen::Vector3d axes_angles(const Eigen::Matrix3d& axes) {
  const Eigen::Vector3d z = axes.col(2);
  const double yaw = std::atan2(z.y(), z.x());
  const double pitch = std::asin(std::clamp(-z.z(), -1.0, 1.0));
  const Eigen::Matrix3d level = camera_axes(yaw, pitch);
  const double roll = std::atan2(axes.col(0).dot(level.col(1)), axes.col(0).dot(level.col(0)));
  return {yaw, pitch, roll};
}

CameraModel CameraModel::from_config(const CameraConfig& c) {
  CameraModel m;
  m.k = cv::Matx33d(c.intrinsics[0], 0, c.intrinsics[2], 0, c.intrinsics[1], c.intrinsics[3], 0, 0,
                    1);
  m.dist = cv::Vec<double, 5>(c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3],
                              c.distortion[4]);
  m.size = cv::Size(static_cast<int>(c.resolution[0]), static_cast<int>(c.resolution[1]));
  m.axes = camera_axes(c.direction[0], c.direction[1], c.roll);
  m.centre = Eigen::Vector3d(c.position[0], c.position[1], c.position[2]);
  return m;
}

void CameraModel::project(const std::vector<cv::Point3d>& points,
                          std::vector<cv::Point2d>& pixels) const {
  // OpenCV's lens model (cv::projectPoints with no rotation or translation: the same figures
  // to 1e-9 px, tests/test_vision.cpp), written out: projectPoints' conversions and checks
  // cost ten times the arithmetic on a shape's few dozen points, and the simulator and the
  // search project some forty shapes a pair.
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  const double fx = k(0, 0), skew = k(0, 1), cx = k(0, 2), fy = k(1, 1), cy = k(1, 2);
  pixels.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Point3d& q = points[i];
    const double iz = q.z != 0 ? 1 / q.z : 1;
    const double x = q.x * iz, y = q.y * iz;
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    pixels[i] = cv::Point2d(fx * xd + skew * yd + cx, fy * yd + cy);
  }
}

namespace {
// The lens model's inverse by iteration: OpenCV's default 5 steps leave hundredths of a pixel
// in the corners of a barrel lens; these leave less than 1e-6 px.
const cv::TermCriteria kInverse(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12);

cv::Matx33d to_cv(const Eigen::Matrix3d& m) {
  return cv::Matx33d(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}
Eigen::Matrix3d to_eigen(const cv::Matx33d& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return r;
}
}  // namespace

StereoRig::StereoRig(const VisionConfig& c)
    : left_(CameraModel::from_config(c.left)), right_(CameraModel::from_config(c.right)) {
  // X2 = R·X1 + T: the right camera's frame from the left's.
  const Eigen::Matrix3d r = right_.axes.transpose() * left_.axes;
  const Eigen::Vector3d t = right_.axes.transpose() * (left_.centre - right_.centre);
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(left_.k, left_.dist, right_.k, right_.dist, left_.size, to_cv(r),
                    cv::Vec3d(t.x(), t.y(), t.z()), r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY,
                    0.0);
  r1_ = cv::Matx33d(r1);
  r2_ = cv::Matx33d(r2);
  p1_ = cv::Matx34d(p1);
  p2_ = cv::Matx34d(p2);
  if (std::abs(p2_(1, 3)) > 1e-9 * std::abs(p2_(0, 3)))
    throw ConfigError({}, "vision.cameras",
                      "the cameras are one above the other: mmprint's rectification needs them "
                      "side by side (a horizontal baseline)");
  f_ = p1_(0, 0);
  cx_ = p1_(0, 2);
  cy_ = p1_(1, 2);
  b_ = -p2_(0, 3) / p2_(0, 0);
  // A rectified point X_r = R1·X1: into the platform, axes_left · R1ᵀ.
  rect_axes_ = left_.axes * to_eigen(r1_).transpose();
}

void StereoRig::rectify_left(const std::vector<cv::Point2d>& raw,
                             std::vector<cv::Point2d>& out) const {
  out.clear();
  if (!raw.empty()) cv::undistortPoints(raw, out, left_.k, left_.dist, r1_, p1_, kInverse);
}

void StereoRig::rectify_right(const std::vector<cv::Point2d>& raw,
                              std::vector<cv::Point2d>& out) const {
  out.clear();
  if (!raw.empty()) cv::undistortPoints(raw, out, right_.k, right_.dist, r2_, p2_, kInverse);
}

bool StereoRig::project_rectified(const Eigen::Vector3d& p, cv::Point2d& l, cv::Point2d& r) const {
  const Eigen::Vector3d x = rect_axes_.transpose() * (p - left_.centre);
  if (x.z() <= 1e-6) return false;
  l = {cx_ + f_ * x.x() / x.z(), cy_ + f_ * x.y() / x.z()};
  r = {l.x + p2_(0, 3) / x.z(), l.y};
  return true;
}

bool StereoRig::triangulate(const cv::Point2d& l, const cv::Point2d& r, double sigma,
                            Eigen::Vector3d& point, Eigen::Matrix3d& cov) const {
  const double d = l.x - r.x;  // disparity: f·b/Z, of b's sign
  if (!(d * b_ > 0)) return false;
  const double y = 0.5 * (l.y + r.y);
  const double z = f_ * b_ / d;           // eq. 18
  const double x = (l.x - cx_) * b_ / d;  // eq. 20: (x1 − cx)·Z/f
  const double yy = (y - cy_) * b_ / d;
  point = left_.centre + rect_axes_ * Eigen::Vector3d(x, yy, z);
  // ∂(X, Y, Z)/∂(x1, x2, y), the centroids independent: x1, x2 of variance σ², y (the mean
  // of two rows) σ²/2.
  Eigen::Matrix3d j;
  const double bd = b_ / d, bd2 = b_ / (d * d);
  j << bd - (l.x - cx_) * bd2, (l.x - cx_) * bd2, 0,  //
      -(y - cy_) * bd2, (y - cy_) * bd2, bd,          //
      -f_ * bd2, f_ * bd2, 0;
  const Eigen::Vector3d var(sigma * sigma, sigma * sigma, 0.5 * sigma * sigma);
  const Eigen::Matrix3d c = j * var.asDiagonal() * j.transpose();
  cov = rect_axes_ * c * rect_axes_.transpose();
  return true;
}

}  // namespace mmprint::vision
