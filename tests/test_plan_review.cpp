// The review `mmprint check` makes of a job's plan: where the platform drives while the nozzle
// extrudes, where the cameras lose the map, and the odometry's drift there.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/plan_review.hpp"

using namespace mmprint;
using runtime::PlanPoint;
using runtime::PlanReview;

namespace {

constexpr double kT = 0.01;  // [s] the control period

// A straight run along +x at `speed`: the nozzle 0.2 m to the platform's left, extruding
// between `from` and `to` [s], the leash dragged between `drag_from` and `drag_to`.
struct Drive {
  double seconds = 10, speed = 0.01;
  double from = 0, to = 1e9;
  double drag_from = 1e9, drag_to = 1e9;
};

void feed(PlanReview& review, const Drive& r) {
  PlanPoint p;
  double e = 0, leash = 0;
  for (int k = 0; k * kT <= r.seconds + 1e-9; ++k) {
    const double t = k * kT;
    p.t = t;
    p.line = 1 + static_cast<std::uint64_t>(t);  // a line a second
    p.q.setZero();
    p.q[0] = r.speed * t;
    p.nozzle = Eigen::Vector3d(p.q[0], 0.2, 0.0002);
    if (t > r.from && t <= r.to) e += 1e-5;
    p.e = e;
    if (t > r.drag_from && t <= r.drag_to) leash += 1e-4;
    p.leash = Eigen::Vector2d(leash, 0);
    review.add(p);
  }
  review.finish();
}

}  // namespace

TEST(PlanReview, APlatformStandingStillIsNeverDriving) {
  const Config c = default_config();
  PlanReview review(c, [](const Eigen::Vector3d&) { return 5; });
  Drive r;
  r.speed = 0;
  feed(review, r);
  EXPECT_TRUE(review.driving().empty());
  EXPECT_TRUE(review.blind().empty());
}

TEST(PlanReview, ADragWhileExtrudingIsAStretchWithItsLengths) {
  const Config c = default_config();
  PlanReview review(c, [](const Eigen::Vector3d&) { return 5; });
  Drive r;
  r.from = 2;
  r.to = 8;
  r.drag_from = 4;
  r.drag_to = 6;
  feed(review, r);
  ASSERT_EQ(review.driving().size(), 1u);
  const runtime::PlanStretch& s = review.driving()[0];
  EXPECT_EQ(s.first_line, 5u);  // t 4.01 s
  EXPECT_EQ(s.last_line, 7u);   // t 6.00 s
  EXPECT_NEAR(s.end - s.start, 2.0 - kT, 1e-9);
  EXPECT_NEAR(s.extruded, 0.02, 1e-4);  // 2 s at 10 mm/s
  EXPECT_NEAR(s.driven, 0.02, 1e-4);
  EXPECT_NEAR(review.extruded(), 0.06, 1e-4);
  // Dragged while travelling (no extrusion): nothing to say.
  PlanReview travel(c, [](const Eigen::Vector3d&) { return 5; });
  r.from = 7;
  feed(travel, r);
  EXPECT_TRUE(travel.driving().empty());
}

TEST(PlanReview, DragsLessThanASecondApartAreOneStretch) {
  const Config c = default_config();
  for (const double gap : {0.5, 1.5}) {
    PlanReview review(c, [](const Eigen::Vector3d&) { return 5; });
    PlanPoint p;
    for (int k = 0; k * kT <= 10; ++k) {
      p.t = k * kT;
      p.q[0] = 0.01 * p.t;
      p.nozzle = Eigen::Vector3d(p.q[0], 0.2, 0);
      p.e += 1e-5;
      const bool dragged = (p.t > 2 && p.t <= 4) || (p.t > 4 + gap && p.t <= 6 + gap);
      if (dragged) p.leash.x() += 1e-4;
      review.add(p);
    }
    review.finish();
    EXPECT_EQ(review.driving().size(), gap < PlanReview::kJoin ? 1u : 2u) << gap;
  }
}

TEST(PlanReview, OutOfViewTheOdometrysDriftGrowsWithTheDistanceRolled) {
  // The cameras see the map for x < 1 m only; the platform drives on at 0.1 m/s. The heading's
  // variance by the stretch's end is the odometry model's: each wheel's k·|d| and its counts'
  // u²/12 a period (the wheel rolls more than a count in each), over the track width squared,
  // and the drift D_θ·t.
  const Config c = default_config();
  const auto in_view = [](const Eigen::Vector3d& pose) { return pose.x() < 1.0 ? 5 : 0; };
  double last = 0;
  for (const double seconds : {20.0, 40.0}) {
    PlanReview review(c, in_view);
    Drive r;
    r.seconds = seconds;
    r.speed = 0.1;
    feed(review, r);
    ASSERT_EQ(review.blind().size(), 1u);
    const runtime::PlanStretch& s = review.blind()[0];
    const double rolled = 0.1 * (seconds - 10);
    EXPECT_NEAR(s.driven, rolled, 3e-3);
    const double u = 2 * std::numbers::pi * c.platform.wheel_radius / c.motor.encoder_counts;
    const double periods = (s.end - s.start) / kT + 1;
    const double b = c.platform.track_width;
    const double var =
        2 * (c.control.odometry.wheel_noise * rolled + periods * u * u / 12) / (b * b) +
        c.control.odometry.drift_noise[1] * (s.end - s.start + kT);
    EXPECT_NEAR(s.drift_heading, std::sqrt(var), 0.02 * std::sqrt(var)) << seconds;
    EXPECT_GT(s.drift_nozzle, s.drift_position);  // the lever arm adds the heading's
    EXPECT_GT(s.drift_position, last);
    last = s.drift_position;
  }
}

TEST(PlanReview, WithoutCamerasTheWholeJobIsOneBlindStretch) {
  const Config c = default_config();
  PlanReview review(c, nullptr);
  feed(review, Drive{});
  EXPECT_FALSE(review.has_cameras());
  ASSERT_EQ(review.blind().size(), 1u);
  EXPECT_NEAR(review.blind()[0].driven, 0.1, 1e-3);
  const runtime::ReviewReport rep = runtime::report(review, "part.gcode", c);
  ASSERT_FALSE(rep.rows.empty());
  EXPECT_EQ(rep.rows.back().first, "cameras");
  EXPECT_NE(rep.rows.back().second.find("odometry alone, the platform rolling 100.0 mm"),
            std::string::npos)
      << rep.rows.back().second;
  EXPECT_TRUE(rep.warnings.empty());  // asked for: not a warning
}

TEST(PlanReview, TheReportWarnsAtEachStretchsFirstLine) {
  const Config c = default_config();
  PlanReview review(c, [](const Eigen::Vector3d& pose) { return pose.x() < 0.05 ? 5 : 0; });
  Drive r;
  r.from = 2;
  r.to = 8;
  r.drag_from = 4;
  r.drag_to = 6;
  feed(review, r);
  const runtime::ReviewReport rep = runtime::report(review, "part.gcode", c);
  ASSERT_EQ(rep.warnings.size(), 2u);
  EXPECT_EQ(rep.warnings[0].where.line, 5u);
  EXPECT_EQ(rep.warnings[0].key, "platform drives while extruding");
  EXPECT_NE(rep.warnings[0].message.find("extrudes 20.0 mm from here to line 7"), std::string::npos)
      << rep.warnings[0].message;
  EXPECT_EQ(rep.warnings[1].key, "out of the target map");
  EXPECT_EQ(rep.warnings[1].where.line, 6u);  // x passes 5 cm at t = 5 s
}
