// The simulated cameras: each frame drawn from the platform's true pose with the calibrated
// cameras of `vision:` — the targets (black discs on white cards), the wall they hang on and
// its clutter (sim.camera.clutter shapes, some of them discs of a target's size: decoys the
// map must tell apart), seen through the lens' distortion, blurred, exposed and noisy
// (sim.camera.*). Deterministic for a given sim.seed and frame number.
//
// Every shape is a polygon of world points projected through cv::projectPoints (the lens
// model the host undistorts with) and filled with anti-aliased, sub-pixel edges, so that a
// disc's image has the perspective and the distortion a real one would.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/vision/stereo_rig.hpp"

namespace mmprint::sim {

// The simulated robot's true cameras: vision.cameras (what the host was calibrated to) with
// sim.camera's resolution, field of view and baseline where they are set — a calibration
// error to simulate.
VisionConfig true_cameras(const Config& config);

class CameraRenderer {
 public:
  explicit CameraRenderer(const Config& config);

  // Camera 0 (left) or 1 (right) at the platform's true pose (x_q, y_q, θ_q); `frame` picks
  // the noise. `out` becomes an 8-bit grey image of the true camera's resolution.
  void render(int camera, const Eigen::Vector3d& pose, std::uint64_t frame, cv::Mat& out) const;
  // The same, but the optics (blur) and the sensor (noise) only inside `regions` — all that a
  // tracking search reads, at a tenth of the cost; elsewhere the scene is left unblurred and
  // noiseless (not for pictures).
  // `stale`, when given: `out` already holds the bare wall of this camera's size but for
  // these regions (the last render into it), which are cleared rather than the whole frame.
  void render(int camera, const Eigen::Vector3d& pose, std::uint64_t frame, cv::Mat& out,
              const std::vector<cv::Rect>& regions,
              const std::vector<cv::Rect>* stale = nullptr) const;

 private:
  struct Shape {
    std::vector<Eigen::Vector3d> outline;  // [m] world, a closed polygon
    double level;                          // [grey] before exposure
    double yaw = 0;  // [rad] where the wall it hangs on faces: seen from behind, the wall hides it
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // [m] of its bounding sphere
    double radius = 0;                                 // [m]
  };
  struct Drawn {                     // a shape as one camera sees it
    std::vector<cv::Point> polygon;  // [1/16 px]
    cv::Rect box;                    // [px] the pixels it may touch
    double level;                    // [grey] exposed
  };
  // The shapes in the camera's view from `pose` (and near one of `windows`, when given),
  // projected.
  std::vector<Drawn> project(int camera, const Eigen::Vector3d& pose,
                             const std::vector<cv::Rect>* windows = nullptr) const;
  // `img` (the view of the frame at `origin`) the wall with `shapes` on it.
  void fill(const std::vector<Drawn>& shapes, cv::Mat& img, cv::Point origin) const;
  void draw(int camera, const Eigen::Vector3d& pose, cv::Mat& img) const;
  cv::Rect noise_offset(int camera, std::uint64_t frame) const;
  void blur(const cv::Mat& in, cv::Mat& out) const;  // sim.camera.blur
  std::array<vision::CameraModel, 2> cameras_;
  std::vector<Shape> shapes_;  // back to front: the wall, clutter, cards, discs
  double wall_level_;
  SimCameraConfig c_;
  cv::Mat blur_kernel_;  // sim.camera.blur's, one axis
  int blur_reach_ = 1;   // [px] its half-width
  cv::Mat noise_;        // a tile of the pixels' noise, read from a different offset each frame
  std::uint64_t seed_;
};

}  // namespace mmprint::sim
