// The odometry EKF with delayed vision poses: a measurement applied late, at its instant with
// the odometry replayed, leaves the filter exactly where applying it on time would have.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mmprint/control/pose_fusion.hpp"

using mmprint::control::OdometryEkf;
using mmprint::control::PoseFusion;

namespace {
constexpr double kTrack = 0.25, kNoise = 1e-5, kDt = 0.01;

// The wheels' travel in period i of a curving drive.
void wheels(int i, double& l, double& r) {
  l = 0.002 + 0.0005 * std::sin(0.05 * i);
  r = 0.0021 + 0.0004 * std::cos(0.03 * i);
}

const Eigen::Matrix3d kR = Eigen::Vector3d(1e-6, 2e-6, 4e-6).asDiagonal();

// Where odometry alone puts the platform after `steps` whole periods and a fraction more,
// moved by an offset inside the gate: what a camera would measure.
Eigen::Vector3d measured_near(int steps, double fraction, const Eigen::Vector3d& offset) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int i = 0; i < steps; ++i) {
    double l, r;
    wheels(i, l, r);
    x = OdometryEkf::motion(x, l, r, kTrack);
  }
  double l, r;
  wheels(steps, l, r);
  return OdometryEkf::motion(x, fraction * l, fraction * r, kTrack) + offset;
}
// A filter reset at t = 0 that has taken `steps` periods of the drive.
PoseFusion driven(int steps, double horizon = 2.0) {
  PoseFusion f(kTrack, kNoise, 0.0, horizon);
  f.reset(0, Eigen::Vector3d::Zero());
  for (int i = 0; i < steps; ++i) {
    double l, r;
    wheels(i, l, r);
    f.predict((i + 1) * kDt, l, r);
  }
  return f;
}
}  // namespace

TEST(PoseFusion, ALateMeasurementEqualsOneOnTime) {
  const Eigen::Vector3d z = measured_near(100, 0, {0.002, -0.001, 0.003});  // at 1.0 s
  // On time: the measurement at the reading of t = 1.0 s, then on to 1.5 s.
  OdometryEkf on_time(kTrack, kNoise);
  on_time.reset(Eigen::Vector3d::Zero());
  for (int i = 0; i < 150; ++i) {
    double l, r;
    wheels(i, l, r);
    on_time.predict(l, r);
    if (i == 99) {
      ASSERT_TRUE(on_time.update(z, kR));
    }
  }
  // Late: the same measurement, stamped 1.0 s, arrives at 1.5 s.
  PoseFusion late = driven(150);
  ASSERT_EQ(late.correct(1.0, z, kR), PoseFusion::Outcome::applied);
  EXPECT_LT((late.pose() - on_time.pose()).norm(), 1e-12);
  EXPECT_LT((late.covariance() - on_time.covariance()).norm(), 1e-15);
  // It moved the estimate (the test would pass for a filter that ignored it otherwise).
  PoseFusion none = driven(150);
  EXPECT_GT((late.pose() - none.pose()).norm(), 1e-3);
}

TEST(PoseFusion, AMeasurementBetweenReadingsSplitsTheStep) {
  // At 0.503 s: 30 % into the step from 0.50 to 0.51 — as if the odometry had been read then.
  const Eigen::Vector3d z = measured_near(50, 0.3, {0.001, 0.002, -0.002});
  OdometryEkf split(kTrack, kNoise);
  split.reset(Eigen::Vector3d::Zero());
  for (int i = 0; i < 80; ++i) {
    double l, r;
    wheels(i, l, r);
    if (i == 50) {
      split.predict(0.3 * l, 0.3 * r);
      ASSERT_TRUE(split.update(z, kR));
      split.predict(0.7 * l, 0.7 * r);
    } else {
      split.predict(l, r);
    }
  }
  PoseFusion f = driven(80);
  ASSERT_EQ(f.correct(0.503, z, kR), PoseFusion::Outcome::applied);
  EXPECT_LT((f.pose() - split.pose()).norm(), 1e-12);
  // A second, later measurement inside the same step keeps the first.
  const Eigen::Vector3d z2 = measured_near(50, 0.7, {-0.001, 0.001, 0.001});
  split.reset(Eigen::Vector3d::Zero());
  for (int i = 0; i < 80; ++i) {
    double l, r;
    wheels(i, l, r);
    if (i == 50) {
      split.predict(0.3 * l, 0.3 * r);
      ASSERT_TRUE(split.update(z, kR));
      split.predict(0.4 * l, 0.4 * r);
      ASSERT_TRUE(split.update(z2, kR));
      split.predict(0.3 * l, 0.3 * r);
    } else {
      split.predict(l, r);
    }
  }
  ASSERT_EQ(f.correct(0.507, z2, kR), PoseFusion::Outcome::applied);
  EXPECT_LT((f.pose() - split.pose()).norm(), 1e-12);
}

TEST(PoseFusion, OutliersAndStaleOrFutureMeasurementsChangeNothing) {
  PoseFusion f(kTrack, kNoise, 0.0, 0.5);
  f.reset(0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 1e-6);
  for (int i = 0; i < 100; ++i) {
    double l, r;
    wheels(i, l, r);
    f.predict((i + 1) * kDt, l, r);
  }
  const Eigen::Vector3d before = f.pose();
  // 5 cm off with millimetre covariances: gated.
  EXPECT_EQ(f.correct(0.9, before + Eigen::Vector3d(0.05, 0, 0), kR), PoseFusion::Outcome::gated);
  EXPECT_GT(f.last_mahalanobis2(), OdometryEkf::kGate999);
  // Older than the half-second horizon; later than the last reading.
  EXPECT_EQ(f.correct(0.3, before, kR), PoseFusion::Outcome::too_old);
  EXPECT_EQ(f.correct(1.2, before, kR), PoseFusion::Outcome::too_new);
  EXPECT_EQ(f.pose(), before);
  EXPECT_EQ(f.counts().gated, 1u);
  EXPECT_EQ(f.counts().too_old, 1u);
  EXPECT_EQ(f.counts().too_new, 1u);
  EXPECT_EQ(f.counts().applied, 0u);
}

TEST(PoseFusion, AMeasurementFromBeforeAResetIsTooOld) {
  // Right after a reset there is no odometry to replay: a pose exposed before it belongs to
  // the old estimate (a frame in flight across a bridge restart) and must not move the new one.
  PoseFusion f(kTrack, kNoise, 0.0, 0.5);
  f.reset(2.0, Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Matrix3d::Identity() * 1e-6);
  EXPECT_EQ(f.correct(1.9, Eigen::Vector3d(0.1, 0.2, 0.3), kR), PoseFusion::Outcome::too_old);
  EXPECT_EQ(f.pose(), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(f.counts().too_old, 1u);
  // At the reset's own instant it is current: applied.
  EXPECT_EQ(f.correct(2.0, Eigen::Vector3d(0.1005, 0.2, 0.3), kR), PoseFusion::Outcome::applied);
  EXPECT_GT(f.pose().x(), 0.1);
}

TEST(OdometryEkf, CountsAddTheirResolutionToTheProcessNoise) {
  // One count of travel on each wheel from a certain pose: the covariance is G·Q·Gᵀ with
  // Q = k·u + u²/12 per wheel; half a count adds half the quantum; standing adds nothing.
  const double u = 0.00087;  // [m] one count of a 50-mm wheel at 360 counts a turn
  for (const double travel : {u, 0.5 * u, 0.0}) {
    OdometryEkf f(kTrack, kNoise, u);
    f.reset(Eigen::Vector3d(0.1, 0.2, 0.3));
    f.predict(travel, travel);
    Eigen::Matrix3d fm;
    Eigen::Matrix<double, 3, 2> g;
    OdometryEkf::jacobians(Eigen::Vector3d(0.1, 0.2, 0.3), travel, travel, kTrack, fm, g);
    const double q = kNoise * travel + u * u / 12 * (travel / u);
    const Eigen::Matrix3d expected = g * (q * Eigen::Matrix2d::Identity()) * g.transpose();
    EXPECT_LT((f.covariance() - expected).norm(), 1e-18) << travel;
  }
}

// A platform standing still, and a camera whose pose sits 1 mm off the estimate with 0.1 mm of
// claimed noise: the wheels add no variance, so without the drift term the covariance stays
// where it was and the camera is refused for as long as the platform stands. With the default
// drift (1e-8 m²/s, 0.1 mm a √s) the gate opens once (1 mm)²/(P + R) falls below 16.27, P =
// 1e-8·(1 + t): at t = 100/16.27 − 2 = 4.15 s (the first pose after it, every 70 ms: 4.20 s),
// and the estimate follows the camera. (Re-localisation, which would end the refusal after
// control.odometry.relocalise_after, is held off here: 60 s.)
TEST(PoseFusion, AStandingPlatformHearsTheCamerasAgain) {
  const Eigen::Matrix3d r = Eigen::Vector3d(1e-8, 1e-8, 1e-8).asDiagonal();
  const Eigen::Vector3d camera(1e-3, 0, 0);
  for (const bool drift : {false, true}) {
    PoseFusion f(kTrack, kNoise, 0.0, 2.0,
                 drift ? Eigen::Vector2d(1e-8, 1e-8) : Eigen::Vector2d::Zero(), 60.0);
    f.reset(0, Eigen::Vector3d::Zero(), r);
    double first = -1;
    for (int i = 1; i <= 1000; ++i) {  // 10 s standing
      f.predict(i * kDt, 0, 0);
      if (i % 7 == 0 && f.correct(i * kDt, camera, r) == PoseFusion::Outcome::applied && first < 0)
        first = i * kDt;
    }
    if (!drift) {
      EXPECT_LT(first, 0) << "refused as long as the platform stands";
      EXPECT_EQ(f.pose()[0], 0);
    } else {
      EXPECT_GT(first, 4.14);
      EXPECT_LT(first, 4.22);
      EXPECT_NEAR(f.pose()[0], camera[0], 0.1e-3);
    }
  }
}

// The same standing platform without the drift term, re-localisation on (1 s): the camera's
// poses agree with each other and not with the estimate; from the first refused one (0.07 s)
// it takes the first pose 1 s later or more (1.12 s, every 70 ms) to replace the estimate.
TEST(PoseFusion, CamerasThatAgreeAgainstTheEstimateReLocaliseIt) {
  const Eigen::Matrix3d r = Eigen::Vector3d(1e-8, 1e-8, 1e-8).asDiagonal();
  const Eigen::Vector3d camera(1e-3, 0, 0.002);
  PoseFusion f(kTrack, kNoise, 0.0, 2.0, Eigen::Vector2d::Zero(), 1.0);
  f.reset(0, Eigen::Vector3d::Zero(), r);
  double relocalised = -1;
  for (int i = 1; i <= 300; ++i) {
    f.predict(i * kDt, 0, 0);
    if (i % 7 != 0) continue;
    const PoseFusion::Outcome o = f.correct(i * kDt, camera, r);
    if (o == PoseFusion::Outcome::relocalised) relocalised = i * kDt;
    if (i * kDt < 1.1) {
      EXPECT_EQ(o, PoseFusion::Outcome::gated) << i;
    } else if (i * kDt > 1.13) {
      EXPECT_EQ(o, PoseFusion::Outcome::applied) << i;
    }
  }
  EXPECT_NEAR(relocalised, 1.12, 1e-9);
  EXPECT_EQ(f.counts().relocalised, 1u);
  EXPECT_EQ(f.counts().inconsistent, 0u);
  EXPECT_NEAR(f.counts().longest_refused, 1.05, 1e-9);
  EXPECT_EQ(f.refused_for(), 0.0);
  EXPECT_LT((f.pose() - camera).norm(), 1e-9);
}

// Poses that disagree among themselves as much as with the estimate (±5 mm, alternately) are
// never believed: no re-localisation, each refusal after the first counted as inconsistent.
TEST(PoseFusion, CamerasThatDisagreeAmongThemselvesAreNeverBelieved) {
  const Eigen::Matrix3d r = Eigen::Vector3d(1e-8, 1e-8, 1e-8).asDiagonal();
  PoseFusion f(kTrack, kNoise, 0.0, 2.0, Eigen::Vector2d::Zero(), 1.0);
  f.reset(0, Eigen::Vector3d::Zero(), r);
  int n = 0;
  for (int i = 1; i <= 1000; ++i) {
    f.predict(i * kDt, 0, 0);
    if (i % 7 != 0) continue;
    const double side = (n++ % 2 == 0) ? 1 : -1;
    EXPECT_EQ(f.correct(i * kDt, Eigen::Vector3d(side * 5e-3, 0, 0), r), PoseFusion::Outcome::gated);
  }
  EXPECT_EQ(f.counts().relocalised, 0u);
  EXPECT_EQ(f.counts().inconsistent, static_cast<std::uint64_t>(n - 1));
  EXPECT_EQ(f.pose(), Eigen::Vector3d::Zero());
  EXPECT_LT(f.counts().longest_refused, 1e-9);
}

// A moving platform whose estimate started 20 mm and 20 mrad from the truth (told the wrong
// start), with a small starting covariance so the gate refuses the cameras: their poses, 40 ms
// old when they arrive, re-localise it, and it then follows the truth within the cameras' noise.
TEST(PoseFusion, AWrongStartIsReLocalisedFromLateCameraPoses) {
  const Eigen::Matrix3d r = Eigen::Vector3d(1e-8, 1e-8, 1e-8).asDiagonal();
  PoseFusion f(kTrack, kNoise, 0.0, 2.0, Eigen::Vector2d::Zero(), 1.0);
  const Eigen::Vector3d wrong(0.02, -0.01, 0.02);
  f.reset(0, wrong, r);
  // The truth: straight along x at 20 mm/s from the origin, heading 0 (the wheels agree).
  const double v = 0.02;
  const auto truth = [&](double t) { return Eigen::Vector3d(v * t, 0, 0); };
  int relocalised = 0;
  for (int i = 1; i <= 400; ++i) {
    const double t = i * kDt;
    f.predict(t, v * kDt, v * kDt);
    if (i % 3 == 0 && t > 0.04) {
      const auto o = f.correct(t - 0.04, truth(t - 0.04), r);
      relocalised += o == PoseFusion::Outcome::relocalised;
    }
  }
  EXPECT_EQ(relocalised, 1);
  // Rewound to the pose's instant and replayed since: on the truth now, not on its
  // heading-rotated odometry.
  EXPECT_LT((f.pose() - truth(400 * kDt)).head<2>().norm(), 0.05e-3);
  EXPECT_LT(std::abs(f.pose()[2]), 0.05e-3);
}
