// A chessboard held in front of the simulated stereo pair: the views `mmprint calibrate-cameras`
// is shown — rendered with the true cameras (sim::true_cameras), so that a
// calibration from them can be checked against what made them, and so that the command can be
// tried without a rig (`bench/chessboard_views` writes them as image files).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/vision/calibration.hpp"
#include "mmprint/vision/stereo_rig.hpp"

namespace mmprint::sim {

// The board's pose in the left camera's frame: x_left = r·x_board + t.
struct BoardPose {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
};

class ChessboardViews {
 public:
  ChessboardViews(const Config& config, const vision::Chessboard& board);

  // `n` poses, each with the whole board (and its white margin) in both images: near and far,
  // tilted up to 40°, turned, towards the images' corners. Deterministic for a seed.
  std::vector<BoardPose> poses(int n, std::uint64_t seed) const;
  // Camera 0 (left) or 1 (right) looking at the board at `pose`: an 8-bit grey image with the
  // lens' distortion, blur and noise of sim.camera.
  void render(int camera, const BoardPose& pose, std::uint64_t frame, cv::Mat& out) const;
  // The board's inner corners' true pixels in a camera (distorted, as found in the image).
  std::vector<cv::Point2d> corners(int camera, const BoardPose& pose) const;

 private:
  // The board's points in a camera's frame.
  Eigen::Vector3d in_camera(int camera, const BoardPose& pose, const Eigen::Vector3d& p) const;
  bool wholly_seen(const BoardPose& pose) const;
  vision::CameraModel cams_[2];
  vision::Chessboard board_;
  SimCameraConfig c_;
};

}  // namespace mmprint::sim
