// G2/G3 against the geometry of the circle: every vertex on it, every chord within the
// sagitta tolerance, no more chords than needed, the end point exact, filament exact.
#include <numbers>
#include <gtest/gtest.h>

#include <cmath>

#include "testing.hpp"

using namespace mmprint;
using mmprint::testing::error_of;
using mmprint::testing::run;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Move> arc_moves(const std::string& text, const Config& c = mmprint::testing::machine_frame_config()) {
  std::vector<Move> out;
  for (const Move& m : run(text, c).moves())
    if (m.source == MoveSource::arc) out.push_back(m);
  return out;
}

// Largest sagitta [m] of the chords about a centre (x, y) [m] and their length [m].
struct ChordStats {
  double max_sagitta = 0, max_radius_error = 0, length = 0;
};
ChordStats chords(const std::vector<Move>& arc, double cx, double cy, double r) {
  ChordStats s;
  for (const Move& m : arc) {
    const Eigen::Vector2d a(m.start.x() - cx, m.start.y() - cy), b(m.end.x() - cx, m.end.y() - cy);
    s.max_radius_error =
        std::max({s.max_radius_error, std::abs(a.norm() - r), std::abs(b.norm() - r)});
    s.max_sagitta = std::max(s.max_sagitta, r - (0.5 * (a + b)).norm());
    s.length += (m.end - m.start).norm();
  }
  return s;
}

}  // namespace

TEST(Arcs, FullCircleWithinTolerance) {
  const auto arc = arc_moves("G21\nG90\nM83\nG1 X10 Y0 F600\nG3 X10 Y0 I-10 J0 E6.2832\n");
  ASSERT_GT(arc.size(), 4u);
  const double r = 10e-3, tol = default_config().gcode.arc_tolerance;
  const ChordStats s = chords(arc, 0, 0, r);
  EXPECT_LT(s.max_radius_error, 1e-15);
  EXPECT_LE(s.max_sagitta, tol * (1 + 1e-9));
  // Not more chords than needed: one fewer would exceed the tolerance.
  const double fewer = 2 * kPi / static_cast<double>(arc.size() - 1);
  EXPECT_GT(r * (1 - std::cos(fewer / 2)), tol);
  // Ends exactly where it started; the filament adds up exactly.
  EXPECT_EQ(arc.back().end.x(), 10e-3);
  EXPECT_EQ(arc.back().end.y(), 0.0);
  EXPECT_NEAR(arc.back().e, 6.2832e-3, 1e-15);
  double de = 0;
  for (const Move& m : arc) de += m.de;
  EXPECT_NEAR(de, 6.2832e-3, 1e-15);
  // Counter-clockwise: the first chord goes up from (10, 0).
  EXPECT_GT(arc.front().end.y(), 0);
  std::printf("full circle r=10 mm: %zu chords, max sagitta %.6f mm (tolerance %.3f mm)\n",
              arc.size(), s.max_sagitta * 1e3, tol * 1e3);
}

TEST(Arcs, ClockwiseQuarter) {
  const auto arc = arc_moves("G1 X10 Y0\nG2 X0 Y-10 I-10 J0\n");
  const ChordStats s = chords(arc, 0, 0, 10e-3);
  for (const Move& m : arc) {
    EXPECT_LE(m.end.y(), 1e-15);
    EXPECT_GE(m.end.x(), -1e-15);
  }
  EXPECT_NEAR(s.length, 5 * kPi * 1e-3, 2e-5);
  EXPECT_EQ(arc.back().end.x(), 0.0);
  EXPECT_EQ(arc.back().end.y(), -10e-3);
}

TEST(Arcs, RadiusFormShortAndLong) {
  const auto shorter = arc_moves("G1 X0 Y0\nG3 X10 Y10 R10\n");
  const auto longer = arc_moves("G1 X0 Y0\nG3 X10 Y10 R-10\n");
  // R > 0: the quarter about (0, 10); R < 0: three quarters about (10, 0).
  EXPECT_LT(chords(shorter, 0, 10e-3, 10e-3).max_radius_error, 1e-15);
  EXPECT_LT(chords(longer, 10e-3, 0, 10e-3).max_radius_error, 1e-15);
  EXPECT_NEAR(chords(shorter, 0, 10e-3, 10e-3).length, 5 * kPi * 1e-3, 2e-5);
  EXPECT_NEAR(chords(longer, 10e-3, 0, 10e-3).length, 15 * kPi * 1e-3, 5e-5);
  EXPECT_EQ(longer.back().end.x(), 10e-3);
  EXPECT_EQ(longer.back().end.y(), 10e-3);
  // G2 with R: the clockwise quarter about (10, 0).
  const auto cw = arc_moves("G1 X0 Y0\nG2 X10 Y10 R10\n");
  EXPECT_LT(chords(cw, 10e-3, 0, 10e-3).max_radius_error, 1e-15);
  EXPECT_NEAR(chords(cw, 10e-3, 0, 10e-3).length, 5 * kPi * 1e-3, 2e-5);
}

TEST(Arcs, RadiusTooShortIsAnError) {
  EXPECT_EQ(error_of("G1 X0 Y0\nG2 X10 Y0 R4\n"),
            "2:11: R 4 mm is shorter than half the chord (5 mm): no circle joins the two points");
  // Within the tolerance of half the chord: a half circle.
  const auto half = arc_moves("G1 X0 Y0\nG2 X10 Y0 R4.995\n");
  EXPECT_LT(chords(half, 5e-3, 0, 5e-3).max_radius_error, 1e-15);
  EXPECT_NE(error_of("G1 X1 Y1\nG2 X1 Y1 R5\n").find("different from its start"),
            std::string::npos);
}

TEST(Arcs, EndPointOffTheCircle) {
  EXPECT_EQ(error_of("G1 X10 Y0\nG3 X0 Y10.5 I-10 J0\n"),
            "2:1: the end point is 0.5000 mm off the circle (radius 10.0000 mm at the start, "
            "10.5000 mm at the end; tolerance 0.01 mm)");
  // Within tolerance (as slicers round I/J to 3 decimals): a spiral that ends exactly.
  const auto arc = arc_moves("G1 X10 Y0\nG3 X0 Y10.004 I-10 J0\n");
  EXPECT_EQ(arc.back().end.y(), 10.004 * 1e-3);  // the same conversion as every point
  EXPECT_EQ(arc.back().end.x(), 0.0);
}

TEST(Arcs, HelixWithTurns) {
  const auto arc = arc_moves("G1 X5 Y0 Z0\nG2 X5 Y0 Z2 I-5 J0 P1\n");
  const ChordStats s = chords(arc, 0, 0, 5e-3);
  EXPECT_LT(s.max_radius_error, 1e-15);
  EXPECT_EQ(arc.back().end.z(), 2e-3);
  // Two turns rising 1 mm each: length 2·√((2π·5)² + 1²) mm.
  EXPECT_NEAR(s.length, 2 * std::hypot(2 * kPi * 5, 1) * 1e-3, 1e-4);
  // Z rises linearly with the angle.
  const double n = static_cast<double>(arc.size());
  for (std::size_t i = 0; i < arc.size(); ++i)
    EXPECT_NEAR(arc[i].end.z(), 2e-3 * static_cast<double>(i + 1) / n, 1e-15);
}

TEST(Arcs, RelativeAndInches) {
  auto arc = arc_moves("G91\nG1 X1 Y1\nG3 X2 Y0 I1 J0\n");
  EXPECT_NEAR(arc.back().end.x(), 3e-3, 1e-15);
  EXPECT_NEAR(arc.back().end.y(), 1e-3, 1e-15);
  arc = arc_moves("G20\nG1 X1 Y0\nG3 X-1 Y0 I-1 J0\n");
  EXPECT_LT(chords(arc, 0, 0, 25.4e-3).max_radius_error, 1e-15);
  EXPECT_NEAR(arc.back().end.x(), -25.4e-3, 1e-15);
}

TEST(Arcs, ToleranceFromTheConfiguration) {
  Config fine = mmprint::testing::machine_frame_config();
  fine.gcode.arc_tolerance = 0.001e-3;
  const std::string text = "G1 X50 Y0\nG3 X-50 Y0 I-50 J0\n";
  const auto coarse_arc = arc_moves(text);
  const auto fine_arc = arc_moves(text, fine);
  EXPECT_GT(fine_arc.size(), 3 * coarse_arc.size());
  EXPECT_LE(chords(fine_arc, 0, 0, 50e-3).max_sagitta, 0.001e-3 * (1 + 1e-6));
  EXPECT_LE(chords(coarse_arc, 0, 0, 50e-3).max_sagitta, 0.01e-3 * (1 + 1e-6));
}

TEST(Arcs, BadArcs) {
  EXPECT_EQ(error_of("G2 X1 Y1\n"), "1:1: G2 needs I/J (centre) or R (radius)");
  EXPECT_EQ(error_of("G2 X1 Y1 I0 J0\n"), "1:10: I and J are both zero: the arc has no radius");
  EXPECT_EQ(error_of("G2 X1 Y1 I1 R1\n"), "1:13: an arc takes either R or I/J, not both");
  EXPECT_EQ(error_of("G2 X1 Y1 I1 K1\n"),
            "1:13: K belongs to G18/G19 arcs, which this machine does not support");
  EXPECT_NE(error_of("G2 X1 Y0 I1 P1000\n").find("P (extra full turns)"), std::string::npos);
}

TEST(Arcs, TooManyChordsIsAnErrorNotAHang) {
  Config tiny = mmprint::testing::machine_frame_config();
  tiny.gcode.arc_tolerance = 1e-9;
  EXPECT_EQ(error_of("G1 X90000 Y0\nG2 X90000 Y0 I-90000 J0 P100\n", tiny),
            "2:1: this arc would need 6.73e+07 chords (radius 90000.0 mm, tolerance 1e-06 mm): "
            "more than 1e+07 is absurd");
  // The same arc at the default tolerance: 673 098 chords, each within it.
  EXPECT_EQ(arc_moves("G1 X90000 Y0\nG2 X90000 Y0 I-90000 J0 P100\n").size(), 673097u);
}

TEST(Arcs, ExtrusionSpreadAlongTheArc) {
  const auto arc = arc_moves("M83\nG1 X10 Y0\nG3 X-10 Y0 I-10 J0 E3\n");
  const double ratio0 = arc.front().de / (arc.front().end - arc.front().start).norm();
  EXPECT_NEAR(ratio0, 3e-3 / (kPi * 10e-3), 1e-3 * ratio0);  // chords are a bit shorter
  for (const Move& m : arc) {
    EXPECT_EQ(m.kind, MoveKind::extrude);
    EXPECT_NEAR(m.de / (m.end - m.start).norm(), ratio0, 1e-9 * ratio0);
  }
}
