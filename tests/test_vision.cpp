// The stereo pipeline against independent references: the rig's geometry round trip, eq. 18
// and 20 against the rectified projection, the triangulation's covariance against finite
// differences and a Monte Carlo, the sub-pixel centroid of a rendered disc, the pose from
// rendered pairs against the true pose, outliers, and the thesis' eq. 19–26.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/core/side_by_side.hpp"
#include "mmprint/sim_camera/camera_renderer.hpp"
#include "mmprint/sim_camera/sim_frames.hpp"
#include "mmprint/vision/disc_detector.hpp"
#include "mmprint/vision/stereo_pose.hpp"
#include "mmprint/vision/thesis_stereo.hpp"

using namespace mmprint;
using vision::Sighting;

namespace {

// The platform-frame position of a world point at a pose.
Eigen::Vector3d in_platform(const Eigen::Vector3d& w, const Eigen::Vector3d& pose) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const double dx = w.x() - pose.x(), dy = w.y() - pose.y();
  return {c * dx + s * dy, -s * dx + c * dy, w.z()};
}

// Exact raw pixels of a platform-frame point in one camera (the lens model applied).
cv::Point2d raw_pixel(const vision::CameraModel& cam, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = cam.to_camera(p);
  std::vector<cv::Point2d> px;
  cam.project({cv::Point3d(q.x(), q.y(), q.z())}, px);
  return px[0];
}

}  // namespace

TEST(Vision, TheLensModelIsOpenCvs) {
  // CameraModel::project writes out cv::projectPoints' model (k1, k2, p1, p2, k3): the same
  // pixels, over the field and past its corners, for a barrel and a pincushion lens with
  // decentring.
  CameraConfig c;
  for (const auto& d : {std::array<double, 5>{-0.28, 0.09, 1e-3, -6e-4, -0.012},
                        std::array<double, 5>{0.12, -0.03, -2e-3, 1e-3, 0.004}}) {
    std::copy(d.begin(), d.end(), c.distortion);
    const vision::CameraModel cam = vision::CameraModel::from_config(c);
    std::vector<cv::Point3d> pts;
    for (double x = -0.8; x <= 0.8; x += 0.1)
      for (double y = -0.6; y <= 0.6; y += 0.1) pts.emplace_back(x, y, 0.4 + 0.3 * (x + 1));
    std::vector<cv::Point2d> ours, theirs;
    cam.project(pts, ours);
    cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.k, cam.dist, theirs);
    ASSERT_EQ(ours.size(), theirs.size());
    for (std::size_t i = 0; i < ours.size(); ++i) EXPECT_LT(cv::norm(ours[i] - theirs[i]), 1e-9);
  }
}

TEST(Vision, CameraAxesAreARotationLookingWhereTheyAreTold) {
  for (double yaw : {0.0, std::numbers::pi / 2, -2.0})
    for (double pitch : {0.0, 0.3}) {
      const Eigen::Matrix3d r = vision::camera_axes(yaw, pitch);
      EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      EXPECT_NEAR(r(2, 2), -std::sin(pitch), 1e-12);          // the axis dips by the pitch
      EXPECT_NEAR(std::atan2(r(1, 2), r(0, 2)), yaw, 1e-12);  // and points at the yaw
      EXPECT_NEAR(r(2, 0), 0.0, 1e-12);                       // image rows stay level
    }
}

TEST(Vision, RectifiedProjectionAndEquations18And20RoundTrip) {
  const Config c = default_config();
  const vision::StereoRig rig(c.vision);
  EXPECT_NEAR(rig.baseline(), 0.12, 1e-9);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d p(0.3 * u(rng), 0.6 + 0.3 * u(rng), 0.2 + 0.1 * u(rng));
    const cv::Point2d pl = raw_pixel(rig.left(), p), pr = raw_pixel(rig.right(), p);
    const cv::Rect image(0, 0, 640, 480);
    if (!image.contains(pl) || !image.contains(pr)) continue;  // the lens model holds inside
    ++inside;
    cv::Point2d l, r;
    ASSERT_TRUE(rig.project_rectified(p, l, r));
    EXPECT_NEAR(l.y, r.y, 1e-9);  // one row
    // The raw pixels, rectified by OpenCV, land where the rectified projection says.
    std::vector<cv::Point2d> rl, rr;
    rig.rectify_left({pl}, rl);
    rig.rectify_right({pr}, rr);
    EXPECT_NEAR(rl[0].x, l.x, 1e-4);
    EXPECT_NEAR(rl[0].y, l.y, 1e-4);
    EXPECT_NEAR(rr[0].x, r.x, 1e-4);
    Eigen::Vector3d back;
    Eigen::Matrix3d cov;
    ASSERT_TRUE(rig.triangulate(l, r, 0.1, back, cov));
    EXPECT_LT((back - p).norm(), 1e-9);
  }
  EXPECT_GT(inside, 100);
}

TEST(Vision, TriangulationCovarianceMatchesFiniteDifferencesAndMonteCarlo) {
  const vision::StereoRig rig(default_config().vision);
  const Eigen::Vector3d p(0.08, 0.55, 0.24);
  cv::Point2d l, r;
  ASSERT_TRUE(rig.project_rectified(p, l, r));
  const double sigma = 0.2;
  Eigen::Vector3d x;
  Eigen::Matrix3d cov;
  ASSERT_TRUE(rig.triangulate(l, r, sigma, x, cov));
  // Finite differences of the point in x1, x2 and the rows (both moved: their mean).
  const auto at = [&](double dx1, double dx2, double dy) {
    Eigen::Vector3d q;
    Eigen::Matrix3d unused;
    rig.triangulate({l.x + dx1, l.y + dy}, {r.x + dx2, r.y + dy}, sigma, q, unused);
    return q;
  };
  const double h = 1e-4;
  Eigen::Matrix3d j;
  j.col(0) = (at(h, 0, 0) - at(-h, 0, 0)) / (2 * h);
  j.col(1) = (at(0, h, 0) - at(0, -h, 0)) / (2 * h);
  j.col(2) = (at(0, 0, h) - at(0, 0, -h)) / (2 * h);
  const Eigen::Matrix3d fd =
      j * Eigen::Vector3d(sigma * sigma, sigma * sigma, 0.5 * sigma * sigma).asDiagonal() *
      j.transpose();
  EXPECT_LT((fd - cov).norm(), 1e-6 * cov.norm());
  // Monte Carlo with four independent centroids.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, sigma);
  Eigen::Matrix3d mc = Eigen::Matrix3d::Zero();
  const int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    Eigen::Vector3d q;
    Eigen::Matrix3d unused;
    rig.triangulate({l.x + n(rng), l.y + n(rng)}, {r.x + n(rng), r.y + n(rng)}, sigma, q, unused);
    mc += (q - p) * (q - p).transpose();
  }
  mc /= kN;
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(std::sqrt(mc(k, k)), std::sqrt(cov(k, k)), 0.03 * std::sqrt(cov(k, k)));
}

TEST(Vision, SubPixelCentroidOfARenderedDisc) {
  // Discs drawn at known sub-pixel places, blurred and noisy: the centroid finds them to a
  // few hundredths of a pixel.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0, sum2 = 0;
  const int kN = 50;
  for (int i = 0; i < kN; ++i) {
    const cv::Point2d c(100 + 40 * u(rng), 80 + 40 * u(rng));
    const double radius = 8 + 10 * u(rng);
    cv::Mat img(240, 320, CV_8UC1, cv::Scalar(150));
    cv::rectangle(
        img,
        cv::Rect(static_cast<int>(c.x - 1.6 * radius), static_cast<int>(c.y - 1.6 * radius),
                 static_cast<int>(3.2 * radius), static_cast<int>(3.2 * radius)),
        cv::Scalar(220), cv::FILLED);
    constexpr int kShift = 8;
    cv::circle(img,
               cv::Point(static_cast<int>(std::lround(c.x * 256)),
                         static_cast<int>(std::lround(c.y * 256))),
               static_cast<int>(std::lround(radius * 256)), cv::Scalar(30), cv::FILLED, cv::LINE_AA,
               kShift);
    cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
    cv::Mat noise(img.size(), CV_16S);
    cv::randn(noise, 0, 2.0);
    cv::Mat wide;
    img.convertTo(wide, CV_16S);
    wide += noise;
    wide.convertTo(img, CV_8U);
    const auto d = vision::find_disc(img, c + cv::Point2d(3, -2), radius, 10);
    ASSERT_TRUE(d.has_value());
    const double e = std::hypot(d->centre.x - c.x, d->centre.y - c.y);
    worst = std::max(worst, e);
    sum2 += e * e;
    // The radius (for windows only) is the thresholded area's: OpenCV's anti-aliased circle
    // draws about half a pixel wider.
    EXPECT_NEAR(d->radius, radius, 1.0);
  }
  EXPECT_LT(std::sqrt(sum2 / kN), 0.026);  // measured 0.0212 px
  EXPECT_LT(worst, 0.072);                 // measured 0.0577 px
  // Nothing there: no disc.
  const cv::Mat blank(240, 320, CV_8UC1, cv::Scalar(150));
  EXPECT_FALSE(vision::find_disc(blank, {100, 100}, 10, 10).has_value());
}

TEST(Vision, PoseFromRenderedPairsAgreesWithTheTruthAndItsCovariance) {
  const Config c = default_config();
  const sim::CameraRenderer renderer(c);
  const vision::StereoLocaliser loc(c.vision);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  double e_xy2 = 0, e_th2 = 0, nees = 0;
  int n = 0;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d truth(0.9 + 1.0 * u(rng), 0.05 * u(rng), 0.12 * u(rng));
    // The prediction a few millimetres and a degree off, as a filter's between frames.
    const Eigen::Vector3d predicted =
        truth + Eigen::Vector3d(0.004 * u(rng), 0.004 * u(rng), 0.015 * u(rng));
    cv::Mat l, r;
    renderer.render(0, truth, static_cast<std::uint64_t>(i), l);
    renderer.render(1, truth, static_cast<std::uint64_t>(i), r);
    vision::PairReport rep;
    const auto fix = loc.locate(l, r, predicted, &rep);
    ASSERT_TRUE(fix.has_value()) << rep.why << " at " << truth.transpose();
    EXPECT_GE(rep.expected, 3);
    EXPECT_EQ(rep.found, rep.expected) << truth.transpose();
    const Eigen::Vector3d e = fix->pose - truth;
    e_xy2 += e.head<2>().squaredNorm();
    e_th2 += e.z() * e.z();
    nees += e.dot(fix->covariance.inverse() * e);
    ++n;
  }
  const double rms_xy = std::sqrt(e_xy2 / n), rms_th = std::sqrt(e_th2 / n);
  EXPECT_LT(rms_xy, 0.165e-3) << "position RMS";  // measured 0.132 mm
  EXPECT_LT(rms_th, 0.28e-3) << "heading RMS";    // measured 0.222 mrad
  // The covariance errs on the safe side: the mean normalised error, 3 if it were exact, is
  // measured 1.18 (the centroids' true noise is below vision.pixel_noise's 0.025 px).
  EXPECT_GT(nees / n, 0.9) << "covariance too pessimistic";
  EXPECT_LT(nees / n, 1.5) << "covariance too optimistic";
}

TEST(Vision, AWrongSightingIsRejected) {
  const Config c = default_config();
  const vision::StereoLocaliser loc(c.vision);
  const Eigen::Vector3d truth(0.31, -0.02, 0.03);
  std::vector<Sighting> seen;
  for (int id : {6, 7, 8, 9, 10}) {
    Sighting s;
    s.id = id;
    const Eigen::Vector3d p = in_platform(loc.target(id), truth);
    s.left = raw_pixel(loc.rig().left(), p);
    s.right = raw_pixel(loc.rig().right(), p);
    ASSERT_TRUE(loc.triangulate(s));
    seen.push_back(s);
  }
  // One sighting is of the neighbouring target (a decoy taken for it): 10 cm off.
  seen[2].id = 9;
  const auto fix = loc.fit(seen, truth + Eigen::Vector3d(0.003, 0.003, 0.01));
  ASSERT_TRUE(fix.has_value());
  EXPECT_EQ(fix->rejected, 1);
  EXPECT_EQ(fix->targets.size(), 4u);
  EXPECT_LT((fix->pose - truth).head<2>().norm(), 1e-6);
  EXPECT_LT(std::abs(fix->pose.z() - truth.z()), 1e-6);
  // Two that disagree with their spacing give no pose.
  std::vector<Sighting> two{seen[0], seen[2]};
  std::string why;
  EXPECT_FALSE(loc.fit(two, truth, &why).has_value());
  EXPECT_NE(why.find("disagree with their mapped spacing"), std::string::npos) << why;
  // One gives no heading.
  EXPECT_FALSE(loc.fit({seen[0]}, truth, &why).has_value());
  EXPECT_NE(why.find("two are needed"), std::string::npos) << why;
}

TEST(Vision, APairWithoutAPoseSaysWhy) {
  const Config c = default_config();
  const vision::StereoLocaliser loc(c.vision);
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(200));
  vision::PairReport rep;
  // Facing away from every wall with targets, far out: none expected.
  EXPECT_FALSE(loc.locate(blank, blank, Eigen::Vector3d(30, 30, 0), &rep).has_value());
  EXPECT_EQ(rep.expected, 0);
  EXPECT_EQ(rep.why, "no target of the map in both cameras' view from the predicted pose");
  // Targets expected but none in the images (a covered lens).
  EXPECT_FALSE(loc.locate(blank, blank, Eigen::Vector3d::Zero(), &rep).has_value());
  EXPECT_GT(rep.expected, 1);
  EXPECT_EQ(rep.why, fmt::format("0 of the {} targets expected in view found in both images: "
                                 "two are needed for a heading",
                                 rep.expected));
}

TEST(Vision, TheThesisEquations19To26GiveThePoseFromTwoTargets) {
  // Noise-free centroids: eq. 18–26 return the true pose, whatever the heading's sign.
  const Config c = default_config();
  const vision::StereoLocaliser loc(c.vision);
  for (const Eigen::Vector3d& truth :
       {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.52, 0.04, 0.08),
        Eigen::Vector3d(1.3, -0.05, -0.11)}) {
    const auto expected = loc.expect(truth);
    ASSERT_GE(expected.size(), 2u);
    Sighting s[2];
    for (int k = 0; k < 2; ++k) {
      s[k].id = expected[static_cast<std::size_t>(k)].id;
      const Eigen::Vector3d p = in_platform(loc.target(s[k].id), truth);
      s[k].left = raw_pixel(loc.rig().left(), p);
      s[k].right = raw_pixel(loc.rig().right(), p);
      ASSERT_TRUE(loc.triangulate(s[k]));
    }
    const auto pose = vision::thesis_pose(loc, s[1], s[0]);  // either order
    ASSERT_TRUE(pose.has_value());
    EXPECT_LT((pose->head<2>() - truth.head<2>()).norm(), 1e-5) << truth.transpose();
    EXPECT_NEAR(pose->z(), truth.z(), 1e-5);
  }
}

TEST(Vision, ScalarKalmanIsTheRunningMeanWithoutProcessNoise) {
  vision::ScalarKalman k(0.0, 4.0);
  const double z[] = {1.0, 3.0, 2.0, 6.0};
  double sum = 0;
  for (int i = 0; i < 4; ++i) {
    sum += z[i];
    EXPECT_NEAR(k.update(z[i]), sum / (i + 1), 1e-12);
  }
}

TEST(Vision, RegionRenderingEqualsTheWholeFrameInsideItsRegions) {
  // --fast renders the optics and the sensor only where the search reads: there, the same
  // pixels as the whole frame's (to a grey level); the pose from either the same to microns.
  const Config c = default_config();
  const sim::CameraRenderer renderer(c);
  const vision::StereoLocaliser loc(c.vision);
  const Eigen::Vector3d truth(0.42, 0.01, 0.04);
  cv::Mat whole[2], part[2];
  std::vector<cv::Rect> regions[2];
  for (const auto& e : loc.expect(truth)) {
    regions[0].emplace_back(static_cast<int>(e.left.x) - 40, static_cast<int>(e.left.y) - 40, 80,
                            80);
    regions[1].emplace_back(static_cast<int>(e.right.x) - 40, static_cast<int>(e.right.y) - 40, 80,
                            80);
  }
  ASSERT_GE(regions[0].size(), 3u);
  for (int k = 0; k < 2; ++k) {
    renderer.render(k, truth, 7, whole[k]);
    renderer.render(k, truth, 7, part[k], regions[static_cast<std::size_t>(k)]);
    for (const cv::Rect& r0 : regions[static_cast<std::size_t>(k)]) {
      const cv::Rect r = r0 & cv::Rect(0, 0, whole[k].cols, whole[k].rows);
      // OpenCV's 8-bit blur rounds its sums by vector lanes: a window may differ by a level.
      EXPECT_LE(cv::norm(whole[k](r), part[k](r), cv::NORM_INF), 1.0);
    }
    EXPECT_GT(cv::norm(whole[k], part[k], cv::NORM_INF), 0.0);  // elsewhere: not rendered alike
  }
  const Eigen::Vector3d predicted = truth + Eigen::Vector3d(0.002, -0.002, 0.005);
  const auto a = loc.locate(whole[0], whole[1], predicted);
  const auto b = loc.locate(part[0], part[1], predicted);
  ASSERT_TRUE(a && b);
  EXPECT_LT((a->pose.head<2>() - b->pose.head<2>()).norm(), 5e-6);
  EXPECT_LT(std::abs(a->pose.z() - b->pose.z()), 1e-5);
}

TEST(Vision, WhereTwoTargetsAreFindableTheRenderedPairGivesAPose) {
  // What `mmprint check` counts (findable: in view of both cameras, imaged at least the
  // detector's smallest radius) against what the pipeline makes of the simulator's frames: a
  // pose where it says two or more, none where it says fewer.
  const Config c = default_config();
  const sim::CameraRenderer renderer(c);
  const vision::StereoLocaliser loc(c.vision);
  int with = 0, without = 0;
  for (const Eigen::Vector3d& truth :
       {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(1.5, -0.4, 0.3),
        Eigen::Vector3d(5.0, -0.4, 0.0), Eigen::Vector3d(10.0, -0.4, 0.0),
        Eigen::Vector3d(5.0, -0.4, std::numbers::pi), Eigen::Vector3d(10.0, -0.4, std::numbers::pi),
        Eigen::Vector3d(0.8, 0.4, 1.2)}) {
    cv::Mat frame[2];
    for (int k = 0; k < 2; ++k) renderer.render(k, truth, 3, frame[k]);
    const int findable = loc.findable(truth);
    const bool located = loc.locate(frame[0], frame[1], truth).has_value();
    EXPECT_EQ(located, findable >= 2) << truth.transpose() << ": " << findable << " findable";
    (findable >= 2 ? with : without)++;
  }
  EXPECT_GE(with, 2);
  EXPECT_GE(without, 2);
}
TEST(Vision, WherePosesAreFindableTheRenderedPairsGiveThem) {
  // The same over a grid of poses in the default room and out of it (up to 3 m beyond its
  // east wall, facing every way): where findable says two or more, the pipeline gives a pose.
  const Config c = default_config();
  const sim::CameraRenderer renderer(c);
  const vision::StereoLocaliser loc(c.vision);
  int yes = 0, yes_located = 0, no = 0;
  for (double x = -0.5; x <= 6.0; x += 0.5)
    for (double y = -1.2; y <= 0.5; y += 0.4)
      for (double th = 0; th < 6.28; th += 0.785) {
        const Eigen::Vector3d truth(x, y, th);
        if (loc.findable(truth) < 2) {
          ++no;
          continue;
        }
        cv::Mat frame[2];
        for (int k = 0; k < 2; ++k) renderer.render(k, truth, 3, frame[k]);
        ++yes;
        yes_located += loc.locate(frame[0], frame[1], truth).has_value();
      }
  // Measured: findable at 287 of the 560 poses, located at 286 of them.
  EXPECT_GE(yes_located, yes * 99 / 100) << yes_located << " of " << yes;
  EXPECT_GE(yes, 250) << "of " << yes + no;
}

TEST(Vision, ACardSeenFromBehindItsWallIsNotDrawn) {
  // One target on a wall facing +x: from in front the disc is in the image, from behind the
  // wall (facing it, a metre away) the image is the wall's grey alone.
  Config c = default_config();
  c.vision.targets = {{1.0, 0.0, 0.2, 0.0}};
  c.sim.camera.clutter = 0;
  c.sim.camera.noise = 0;
  const sim::CameraRenderer renderer(c);
  const auto darkest = [&](const Eigen::Vector3d& pose) {
    cv::Mat frame;
    renderer.render(0, pose, 1, frame);
    double least = 0, most = 0;
    cv::minMaxLoc(frame, &least, &most);
    return least;
  };
  // A heading from which the left camera sees it, a metre in front; the mirror pose behind.
  const vision::StereoLocaliser loc(c.vision);
  double heading = 0;
  while (heading < 7 && loc.expect(Eigen::Vector3d(2.0, 0.0, heading)).empty()) heading += 0.05;
  ASSERT_LT(heading, 7.0);
  EXPECT_LT(darkest(Eigen::Vector3d(2.0, 0.0, heading)), 60.0);  // the disc: 30 levels
  EXPECT_GT(darkest(Eigen::Vector3d(0.0, 0.0, heading + std::numbers::pi)), 100.0);  // the wall
}

TEST(Vision, TheSearchGateFollowsThePredictionAndOpensWhenAPairGivesNoPose) {
  // The simulator renders only the windows the search reads, around where the estimate puts
  // the targets: from the truth, a pose and a gate of a few pixels; from an estimate 8 mm
  // off (about 9 px, beyond that gate), no pose and the gate back at vision.match_gate; from
  // the same estimate again, the pose found within it.
  const Config c = default_config();
  const Eigen::Vector3d truth(0.42, 0.01, 0.04);
  vision::CameraPoseSource source(c.vision, std::make_unique<sim::SimFrames>(
                                                c, [&] { return truth; }, true));
  EXPECT_EQ(source.gate(), c.vision.match_gate);
  std::vector<TimedPose> poses;
  double t = 0;
  const auto pair_from = [&](const Eigen::Vector3d& estimate) {
    poses.clear();
    const std::uint64_t before = source.pairs();
    for (; source.pairs() == before; t += 0.01) source.poll(t, estimate, poses);
    return poses.empty() ? std::optional<Eigen::Vector3d>() : poses.back().pose;
  };
  const auto first = pair_from(truth);
  ASSERT_TRUE(first);
  EXPECT_LT((first->head<2>() - truth.head<2>()).norm(), 2e-4);
  EXPECT_LT(source.gate(), 3.0);  // 2 px and three times the targets' offsets (a few 0.01 px)
  const Eigen::Vector3d off = truth + Eigen::Vector3d(0.008, 0, 0);
  EXPECT_FALSE(pair_from(off));
  EXPECT_EQ(source.gate(), c.vision.match_gate);
  const auto again = pair_from(off);
  ASSERT_TRUE(again);
  EXPECT_LT((again->head<2>() - truth.head<2>()).norm(), 2e-4);
  EXPECT_EQ(source.gate(), c.vision.match_gate);  // 2 + 3 × 9 px, at most the configured gate
}

TEST(Vision, SideBySideRunsBothHalvesAndPassesOnWhatTheyThrow) {
  SideBySide& lanes = SideBySide::shared();
  for (int round = 0; round < 200; ++round) {
    int done[2] = {0, 0};
    lanes.run([&](int k) { done[k] += k + 1; });
    ASSERT_EQ(done[0], 1);
    ASSERT_EQ(done[1], 2);
  }
  EXPECT_THROW(lanes.run([](int k) {
    if (k == 1) throw std::runtime_error("the worker's half");
  }),
               std::runtime_error);
  EXPECT_THROW(lanes.run([](int k) {
    if (k == 0) throw std::invalid_argument("the caller's half");
  }),
               std::invalid_argument);
  // Called again from inside a half (the worker taken): both halves there, in order.
  std::vector<int> inner;
  lanes.run([&](int k) {
    if (k == 0) lanes.run([&](int j) { inner.push_back(j); });
  });
  EXPECT_EQ(inner, (std::vector<int>{0, 1}));
}
