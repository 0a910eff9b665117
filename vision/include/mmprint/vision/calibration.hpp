// The stereo pair's calibration from views of a chessboard (Zhang's method, as OpenCV's
// calib3d implements it): each camera's intrinsics and lens distortion (cv::calibrateCamera),
// then the pair's relative pose (cv::stereoCalibrate with the intrinsics fixed), and from it
// the right camera's place on the platform relative to the left's.
//
// The board is a printed chessboard of `cols` × `rows` inner corners (where four squares meet)
// and `square` metres a side, held still in front of both cameras in varied poses: near the
// image corners, tilted 20-40° about both axes, near and far (what the lens model needs to be
// observable). The left camera's own place on the platform is not observable from the board:
// it stays as configured (measure it on the robot).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>

#include "mmprint/core/config.hpp"

namespace mmprint::vision {

struct Chessboard {
  int cols = 9, rows = 6;  // inner corners
  double square = 0.025;   // [m]
  // The inner corners in the board's frame (z = 0), row by row, as found in the images.
  std::vector<cv::Point3f> corners() const;
};

// The board's inner corners in a grey image, refined to sub-pixel (cv::cornerSubPix); nothing
// when the whole board is not seen.
std::optional<std::vector<cv::Point2f>> find_chessboard(const cv::Mat& grey,
                                                        const Chessboard& board);

struct CameraCalibration {
  double intrinsics[4] = {0, 0, 0, 0};    // [px] fx, fy, cx, cy
  double distortion[5] = {0, 0, 0, 0, 0};  // [1] k1, k2, p1, p2, k3
  cv::Size size;
  double rms = 0;                          // [px] reprojection error over every view
  std::vector<double> view_rms;            // [px] each view's
};

struct StereoCalibration {
  CameraCalibration left, right;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();  // left camera → right camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // [m]: x_right = r·x_left + t
  double rms = 0;                                    // [px] both cameras, the pair's fit
  int views = 0;
};

// The lens distortion estimated: radial (k1, k2; p1 = p2 = k3 = 0), or all five of OpenCV's
// model (for strong or decentred lenses, with many views).
enum class LensModel { radial, full };

// Both cameras' corners of the same views (each view seen by both). Throws Error with the
// reason when there are fewer than 3 views or the fit fails.
StereoCalibration calibrate_stereo(const std::vector<std::vector<cv::Point2f>>& left,
                                   const std::vector<std::vector<cv::Point2f>>& right,
                                   const Chessboard& board, cv::Size size,
                                   LensModel lens = LensModel::radial);

// The calibration into a configuration's cameras: intrinsics, distortion and resolution of
// both, and the right camera's position, direction and roll from the left's and the pair's
// (r, t); vision.pixel_noise raised to the pair's reprojection RMS if it is below.
void apply_calibration(const StereoCalibration& calibration, VisionConfig& vision);

}  // namespace mmprint::vision
