// The platform's pose (x_q, y_q, θ_q) from a stereo pair of images and the map of targets.
//
// 1. Expect: the predicted pose (the filter's) puts each mapped target somewhere in both
//    images; those in front of both cameras, inside both images and facing them are looked
//    for (the map is the data association: targets need no codes).
// 2. Find: the disc nearest each expected place within vision.match_gate (disc_detector.hpp),
//    in each image; from each centroid, the offset of a disc's image centroid from its
//    centre's image at the predicted pose (perspective and lens: the projected outline's
//    area centroid less the projected centre) is taken off; both then rectified (undistorted
//    onto the pair's common rows).
// 3. Triangulate: eq. 18 and 20 give each target's position on the platform, with its
//    covariance from the centroids' noise (vision.pixel_noise); a pair whose rows differ by
//    more than 4 σ is not one target and is dropped.
// 4. Fit: the planar rigid motion that carries the platform-frame points onto the map —
//    weighted least squares (Gauss–Newton on x, y, θ; each point weighted by the inverse of
//    its rotated covariance); its covariance (Jᵀ·W·J)⁻¹. With three targets or more, the one
//    whose residual fails χ²(2 dof, 99.9 %) is dropped and the rest refitted, until all agree;
//    two targets must agree with their mapped spacing.
// Two targets are enough; with one the heading is unknown and no pose is given.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/core/side_by_side.hpp"
#include "mmprint/vision/disc_detector.hpp"
#include "mmprint/vision/stereo_rig.hpp"

namespace mmprint::vision {

// A target seen by both cameras.
struct Sighting {
  int id = -1;                                      // row in the map
  cv::Point2d left, right;                          // [px] raw centroids
  cv::Point2d left_rect, right_rect;                // [px] rectified
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // [m] in the platform frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct PoseFix {
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // [m, m, rad] x_q, y_q, θ_q
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::vector<int> targets;  // the map rows used
  int rejected = 0;          // sightings the fit dropped as outliers
  double chi2 = 0;           // weighted residual of the fit
};

// What a pair of images showed, for the logs and the pictures.
struct PairReport {
  int expected = 0;  // targets the predicted pose put in view of both cameras
  int found = 0;     // of those, seen in both images
  std::vector<Sighting> sightings;
  // [px] The farthest a target found in both images lay from where it was expected (the
  // prediction's error, as the pair saw it): what the next search's gate is set from.
  double offset = 0;
  std::string why;  // why no pose ("" with one)
};

// Where a search reads a pair: in each image, the windows around the targets expected in view.
struct SearchWindows {
  std::vector<cv::Rect> left, right;
};

class StereoLocaliser {
 public:
  explicit StereoLocaliser(const VisionConfig& config);

  const StereoRig& rig() const { return rig_; }

  struct Expected {
    int id;
    cv::Point2d left, right;  // [px] raw: the projected centre
    double radius;            // [px] the disc's expected radius
    // [px] where the centroid of the disc's image lies from its projected centre: seen
    // obliquely and through the lens, a disc's image is not centred on its centre's image
    // (0.2 px and more at 45°) — taken off the measured centroids.
    cv::Point2d left_bias, right_bias;
  };
  // The targets the pose (x_q, y_q, θ_q) puts in view of both cameras.
  std::vector<Expected> expect(const Eigen::Vector3d& pose) const;
  // How many of them image at least kFindableRadius: two or more give a pose.
  int findable(const Eigen::Vector3d& pose) const;
  // [px] A disc imaged smaller is not counted on: measured on the simulator's frames at 2 505
  // poses in and around the default room (tests/test_vision.cpp), a pair with two discs of at
  // least 3 px gave a pose at 2 253 of its 2 266 (99.4 %); with 2.5 px, the detector's own
  // least, 43 such pairs gave none (at 3.5 m and more, small discs 10 cm apart).
  static constexpr double kFindableRadius = 3.0;

  // The windows find_disc reads around `expected` within `gate` [px] (what locate reads).
  SearchWindows search_windows(const std::vector<Expected>& expected, double gate) const;
  double match_gate() const { return gate_; }  // [px] vision.match_gate: the widest gate

  // The whole pipeline on an 8-bit grey pair.
  std::optional<PoseFix> locate(const cv::Mat& left, const cv::Mat& right,
                                const Eigen::Vector3d& predicted,
                                PairReport* report = nullptr) const;
  // The same with the targets `predicted` puts in view already expected (expect(predicted)),
  // each looked for within `gate` [px] of where it is expected (at most vision.match_gate).
  std::optional<PoseFix> locate(const cv::Mat& left, const cv::Mat& right,
                                const Eigen::Vector3d& predicted,
                                const std::vector<Expected>& expected, double gate,
                                PairReport* report = nullptr, SideBySide* lanes = nullptr) const;

  // Steps 3 and 4 alone, from raw centroids (for the tests).
  bool triangulate(Sighting& s) const;
  std::optional<PoseFix> fit(std::vector<Sighting> sightings, const Eigen::Vector3d& initial,
                             std::string* why = nullptr) const;

  // A target's centre and face direction in the world.
  const Eigen::Vector3d& target(int id) const { return map_[static_cast<std::size_t>(id)]; }
  double target_yaw(int id) const { return yaw_[static_cast<std::size_t>(id)]; }
  int targets() const { return static_cast<int>(map_.size()); }

 private:
  StereoRig rig_;
  std::vector<Eigen::Vector3d> map_;
  std::vector<double> yaw_;
  double radius_;  // [m] of a disc
  double sigma_;   // [px]
  double gate_;    // [px]
};

}  // namespace mmprint::vision
