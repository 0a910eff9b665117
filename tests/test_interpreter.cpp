#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "testing.hpp"

using namespace mmprint;
using mmprint::testing::error_of;
using mmprint::testing::machine_frame_config;
using mmprint::testing::run;

namespace {
constexpr double kMm = 1e-3;
constexpr double kEps = 1e-12;

void expect_at(const Move& m, double x_mm, double y_mm, double z_mm) {
  EXPECT_NEAR(m.end.x(), x_mm * kMm, kEps) << "line " << m.line;
  EXPECT_NEAR(m.end.y(), y_mm * kMm, kEps) << "line " << m.line;
  EXPECT_NEAR(m.end.z(), z_mm * kMm, kEps) << "line " << m.line;
}
}  // namespace

TEST(Interpreter, LinearMovesAndFeed) {
  const auto r = run("G1 X10 Y20 Z0.3 F3000\nG0 X0\nG1 E1\n");
  const auto m = r.moves();
  ASSERT_EQ(m.size(), 3u);
  expect_at(m[0], 10, 20, 0.3);
  EXPECT_NEAR(m[0].feed, 0.05, kEps);  // 3000 mm/min
  EXPECT_EQ(m[0].kind, MoveKind::travel);
  EXPECT_EQ(m[0].line, 1u);
  expect_at(m[1], 0, 20, 0.3);
  EXPECT_NEAR(m[1].feed, 0.05, kEps);         // G0 shares the modal F (Marlin)
  EXPECT_EQ(m[2].kind, MoveKind::unretract);  // E only, forward
  EXPECT_NEAR(m[2].de, 1 * kMm, kEps);
  EXPECT_EQ(m[2].start, m[2].end);
  // Before any F: the configured default feed.
  EXPECT_NEAR(run("G1 X1\n").moves()[0].feed, default_config().gcode.default_feed, kEps);
}

TEST(Interpreter, MoveChainIsContinuous) {
  const auto m = run("G1 X1 Y1\nG1 X2\nG1 Y5 E1\nG1 Z1\n").moves();
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0].start, Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i < m.size(); ++i) EXPECT_EQ(m[i].start, m[i - 1].end);
  EXPECT_EQ(m[2].kind, MoveKind::extrude);
}

TEST(Interpreter, NullMovesProduceNothing) {
  const auto r = run("G1 F1200\nG1 X0 Y0\nG1 X5\nG1 X5\n");
  EXPECT_EQ(r.moves().size(), 1u);
}

TEST(Interpreter, RelativeAndAbsolute) {
  const auto m = run("G1 X10 Y10\nG91\nG1 X1 Y-2\nG1 X1\nG90\nG1 X0\n").moves();
  expect_at(m[1], 11, 8, 0);
  expect_at(m[2], 12, 8, 0);
  expect_at(m[3], 0, 8, 0);
}

TEST(Interpreter, ExtruderModesAsMarlin) {
  // M83: relative E.
  auto m = run("M83\nG1 X100 E1\nG1 X200 E1\n").moves();
  EXPECT_NEAR(m[1].e, 2 * kMm, kEps);
  // M82: absolute E.
  m = run("M82\nG1 X100 E1\nG1 X200 E1.5\n").moves();
  EXPECT_NEAR(m[1].de, 0.5 * kMm, kEps);
  // G90 after M83 makes E absolute again (Marlin clears the E mode bits).
  m = run("M83\nG90\nG1 X100 E1\nG1 X200 E1\n").moves();
  EXPECT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[1].de, 0.0, kEps);
  EXPECT_EQ(m[1].kind, MoveKind::travel);
  // G91 after M82 makes E relative.
  m = run("M82\nG91\nG1 X100 E1\nG1 X100 E1\n").moves();
  EXPECT_NEAR(m[1].e, 2 * kMm, kEps);
  // M82 after G91 keeps XYZ relative, E absolute.
  m = run("G91\nM82\nG1 X100 E1\nG1 X100 E1.5\n").moves();
  expect_at(m[1], 200, 0, 0);
  EXPECT_NEAR(m[1].e, 1.5 * kMm, kEps);
}

TEST(Interpreter, CumulativeFilamentAcrossG92) {
  const auto m = run("M82\nG1 X100 E1\nG1 X200 E2\nG92 E0\nG1 X300 E0.5\nG1 E-0.5\nG1 E0.5\n").moves();
  ASSERT_EQ(m.size(), 5u);
  EXPECT_NEAR(m[2].e, 2.5 * kMm, kEps);
  EXPECT_EQ(m[3].kind, MoveKind::retract);
  EXPECT_NEAR(m[3].e, 1.5 * kMm, kEps);
  EXPECT_EQ(m[4].kind, MoveKind::unretract);
  EXPECT_NEAR(m[4].e, 2.5 * kMm, kEps);
}

TEST(Interpreter, G92ShiftsAndHoming) {
  const auto m =
      run("G1 X10 Y10 Z5\nG92 X0 Y0\nG1 X5 Y5\nG28 X\nG1 X1\nG28\nG92 Z1\nG1 Z2\n").moves();
  expect_at(m[1], 15, 15, 5);  // machine frame: the G92 shift is undone
  expect_at(m[2], 0, 15, 5);   // G28 X homes X only
  EXPECT_EQ(m[2].source, MoveSource::home);
  expect_at(m[3], 1, 15, 5);  // and cleared X's shift
  expect_at(m[4], 0, 0, 0);   // G28 homes all
  expect_at(m[5], 0, 0, 1);   // G92 Z1 at Z0, then Z2 is machine Z1
  // Prusa's G28 W homes all axes.
  expect_at(run("G1 X3 Y4 Z5\nG28 W\n").moves()[1], 0, 0, 0);
}

TEST(Interpreter, Inches) {
  const auto m = run("G20\nG1 X1 Y0.5 E0.1 F10\nG21\nG1 X1\n").moves();
  expect_at(m[0], 25.4, 12.7, 0);
  EXPECT_NEAR(m[0].de, 2.54 * kMm, kEps);
  EXPECT_NEAR(m[0].feed, 254.0 / 60000.0, kEps);  // 10 in/min
  expect_at(m[1], 1, 12.7, 0);
}

TEST(Interpreter, PartPlacement) {
  Config c = machine_frame_config();
  c.part.origin = {1.0, 2.0, 0.1};
  c.part.yaw = std::acos(-1.0) / 2;  // 90°: G-code X becomes world Y
  const auto m = run("G1 X10 Y5 Z1\n", c).moves();
  EXPECT_NEAR(m[0].end.x(), 1.0 - 0.005, kEps);
  EXPECT_NEAR(m[0].end.y(), 2.0 + 0.010, kEps);
  EXPECT_NEAR(m[0].end.z(), 0.1 + 0.001, kEps);
  EXPECT_NEAR(m[0].start.x(), 1.0, kEps);  // the G-code origin
}

TEST(Interpreter, SpeedAndFlowFactors) {
  const auto m = run("M220 S50\nM221 S95\nG1 X10 E1 F6000\n").moves();
  EXPECT_NEAR(m[0].feed, 0.05, kEps);
  EXPECT_NEAR(m[0].flow, 0.95, kEps);
  EXPECT_NEAR(m[0].de, 1 * kMm, kEps);  // e stays as commanded; the extruder applies flow
}

TEST(Interpreter, Actions) {
  const auto r =
      run("G4 P500\nG4 S2\nM104 S215\nM109 S220\nM140 S60\nM190 R55\nM106 S127.5\nM107\n"
          "M73 P25 R10\nM117 Hello world ; note\nM400\nM84\nM84 S600\n");
  const auto d = r.actions(ActionKind::dwell);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d[0].value, 0.5);
  EXPECT_DOUBLE_EQ(d[1].value, 2.0);
  const auto t = r.actions(ActionKind::temperature);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].heater, Heater::hotend);
  EXPECT_FALSE(t[0].wait);
  EXPECT_DOUBLE_EQ(t[1].value, 220);
  EXPECT_TRUE(t[1].wait);
  EXPECT_EQ(t[2].heater, Heater::bed);
  EXPECT_DOUBLE_EQ(t[3].value, 55);
  EXPECT_TRUE(t[3].wait);
  const auto f = r.actions(ActionKind::fan);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_DOUBLE_EQ(f[0].value, 0.5);
  EXPECT_DOUBLE_EQ(f[1].value, 0.0);
  const auto p = r.actions(ActionKind::progress);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].value, 25);
  EXPECT_DOUBLE_EQ(p[0].value2, 600);
  const auto msg = r.actions(ActionKind::message);
  ASSERT_EQ(msg.size(), 1u);
  EXPECT_EQ(msg[0].text, "Hello world");
  EXPECT_EQ(r.actions(ActionKind::sync).size(), 1u);
  const auto off = r.actions(ActionKind::motors_off);
  ASSERT_EQ(off.size(), 2u);
  EXPECT_TRUE(std::isnan(off[0].value));
  EXPECT_DOUBLE_EQ(off[1].value, 600);
  EXPECT_EQ(r.warnings(), 0u);
}

TEST(Interpreter, EmergencyStopEndsTheJob) {
  const auto r = run("G1 X1\nM112\nG1 X2\n");
  EXPECT_EQ(r.moves().size(), 1u);
  ASSERT_EQ(r.actions(ActionKind::emergency_stop).size(), 1u);
  EXPECT_EQ(r.items.back().action.kind, ActionKind::emergency_stop);
}

TEST(Interpreter, Tools) {
  EXPECT_EQ(run("T0\nG1 X1\n").actions(ActionKind::tool_change).size(), 0u);
  EXPECT_EQ(error_of("G1 X1\nT1\n"),
            "2:1: tool T1 does not exist: this machine has 1 extruder (gcode.extruders)");
  EXPECT_EQ(error_of("M104 S200 T3\n").substr(0, 4), "1:11");
  Config c = machine_frame_config();
  c.gcode.extruders = 2;
  const auto r = run("T1\nG1 X100 E1\n", c);
  ASSERT_EQ(r.actions(ActionKind::tool_change).size(), 1u);
  EXPECT_EQ(r.moves()[0].extruder, 1);
}

TEST(Interpreter, MachineLimitsWithinTheConfiguration) {
  const auto r = run("M201 X500 Y400 Z100 E3000\nM203 X100 Z5\nM204 P800 T900 R2000\nM205 J0.01\n");
  const auto l = r.actions(ActionKind::limits);
  ASSERT_EQ(l.size(), 5u);  // the initial snapshot and one per command
  const MotionLimits& last = l.back().limits;
  EXPECT_NEAR(last.max_accel_xy, 0.4, kEps);  // the smaller of X and Y
  EXPECT_NEAR(last.max_accel_z, 0.1, kEps);
  EXPECT_NEAR(last.max_accel_e, 3.0, kEps);
  EXPECT_NEAR(last.max_velocity_xy, 0.1, kEps);
  EXPECT_NEAR(last.max_velocity_z, 0.005, kEps);
  EXPECT_NEAR(last.accel_print, 0.8, kEps);
  EXPECT_NEAR(last.accel_travel, 0.9, kEps);
  EXPECT_NEAR(last.accel_retract, 2.0, kEps);
  EXPECT_NEAR(last.junction_deviation, 0.01e-3, 1e-15);
  EXPECT_EQ(r.warnings(), 0u);
  // Above the machine's own: capped, with a warning; an error with --strict.
  const auto capped = run("M203 X500\n");
  EXPECT_NEAR(capped.actions(ActionKind::limits).back().limits.max_velocity_xy,
              default_config().motion.max_velocity_xy, kEps);
  EXPECT_EQ(capped.warnings(), 1u);
  EXPECT_NE(error_of("M203 X500\n", machine_frame_config(), true).find("an error with --strict"),
            std::string::npos);
  // The move carries the acceleration of its kind.
  const auto m = run("M204 P800 T900 R2000\nM83\nG1 X1\nG1 X101 E1\nG1 E-1\n").moves();
  EXPECT_NEAR(m[0].accel, 0.9, kEps);
  EXPECT_NEAR(m[1].accel, 0.8, kEps);
  EXPECT_NEAR(m[2].accel, 2.0, kEps);
}

TEST(Interpreter, FirmwareRetraction) {
  Config c = machine_frame_config();
  c.gcode.retraction.zlift = 0.4e-3;
  c.gcode.retraction.unretract_extra = 0.1e-3;
  const auto m = run("G1 X5 Z1\nG10\nG10\nG1 X10\nG11\nG11\nM207 S2 F1800\nG10\n", c).moves();
  ASSERT_EQ(m.size(), 8u);
  EXPECT_EQ(m[1].kind, MoveKind::retract);
  EXPECT_NEAR(m[1].de, -0.8e-3, kEps);
  EXPECT_NEAR(m[1].feed, c.gcode.retraction.speed, kEps);
  EXPECT_EQ(m[1].source, MoveSource::firmware_retract);
  expect_at(m[2], 5, 0, 1.4);  // the lift; the second G10 did nothing
  expect_at(m[3], 10, 0, 1.4);
  expect_at(m[4], 10, 0, 1.0);  // G11 lowers, then primes
  EXPECT_EQ(m[5].kind, MoveKind::unretract);
  EXPECT_NEAR(m[5].de, 0.9e-3, kEps);
  EXPECT_NEAR(m[6].de, -2e-3, kEps);  // M207 S2 F1800
  EXPECT_NEAR(m[6].feed, 0.03, kEps);
  EXPECT_NEAR(m[6].end.z(), 1.0e-3, kEps);  // retracts where G11 left the nozzle, then lifts
  EXPECT_NEAR(m[7].end.z(), 1.4e-3, kEps);
}

TEST(Interpreter, UnknownAndSkippedCodes) {
  auto r = run("M999 S1\nG29\nM115 U3.10.1\nM862.3 P \"MK3S\"\nG1 X1\n");
  EXPECT_EQ(r.warnings(), 1u);
  EXPECT_EQ(r.diagnostics.size(), 4u);
  EXPECT_EQ(r.diagnostics[0].where.line, 1u);
  EXPECT_EQ(r.diagnostics[0].message, "unknown command M999: ignored");
  EXPECT_EQ(r.moves().size(), 1u);
  EXPECT_EQ(error_of("M999\n", machine_frame_config(), true),
            "1:1: unknown command M999: ignored (an error with --strict)");
  // Notes do not fail --strict.
  EXPECT_EQ(error_of("G29\nM115\n", machine_frame_config(), true), "");
}

TEST(Interpreter, ParameterErrors) {
  EXPECT_EQ(error_of("G1 X1 Q2\n"), "1:7: G1 does not take a parameter Q");
  EXPECT_EQ(error_of("G1 X\n"), "1:4: X needs a number");
  EXPECT_EQ(error_of("G1 F-100 X1\n"), "1:4: F -100 is negative: a feed rate must be positive");
  EXPECT_EQ(error_of("G90 X1\n"), "1:5: G90 does not take a parameter X");
  EXPECT_EQ(error_of("G92 X1 G1 Y2\n"),
            "1:8: G92 and G1 on one line would share their parameters: put them on separate "
            "lines");
  EXPECT_NE(error_of("G18\n").find("only supports G17"), std::string::npos);
  EXPECT_NE(error_of("G1 X200000\n").find("absurd"), std::string::npos);
  EXPECT_NE(error_of("G91\nG1 X60000\nG1 X60000\n").find("3:4: X goes to 120000"),
            std::string::npos);
  EXPECT_NE(error_of("M104 S900\n").find("above this machine's hotend limit"), std::string::npos);
  EXPECT_NE(error_of("M140 S-5\n").find("negative"), std::string::npos);
  EXPECT_NE(error_of("G4 S-1\n").find("negative"), std::string::npos);
  EXPECT_NE(error_of("G4 S100000\n").find("absurd"), std::string::npos);
  EXPECT_NE(error_of("G1 F9000000\n").find("absurd"), std::string::npos);
  EXPECT_NE(error_of("M106 S300\n").find("S must be from 0 to 255"), std::string::npos);
  EXPECT_NE(error_of("M73 P120\n").find("P must be from 0 to 100"), std::string::npos);
  EXPECT_NE(error_of("M104 S\"hot\"\n").find("S needs a number, not a string"), std::string::npos);
  EXPECT_NE(error_of("G10 P1 S200\n").find("not supported"), std::string::npos);
}

// Klipper's two extrusion checks, at their line: a line too wide for the nozzle, and too
// much filament pushed or pulled in place.
TEST(Interpreter, ExtrusionLimitsAsKlipper) {
  // The Original Prusa MK3S's intro line (its stock start G-code): 9 mm over 60 mm, then
  // 12.5 mm over 40 mm, 0.752 mm², under the default 1 mm².
  const std::string intro = "M83\nG1 Y-3 F1000\nG1 X60 E9\nG1 X100 E12.5\n";
  EXPECT_EQ(run(intro).moves().size(), 3u);
  // Klipper's default, 4 × (0.4 mm)², refuses it.
  Config klipper = machine_frame_config();
  klipper.print_head.max_extrude_cross_section = 0.64e-6;
  EXPECT_EQ(error_of(intro, klipper).substr(0, 81),
            "4:9: extrudes a line of 0.752 mm² (12.500 mm of 1.75-mm filament over 40.000 mm)");
  // 5 mm over 10 mm: 1.203 mm²; M221 counts, the filament's diameter too.
  EXPECT_NE(error_of("M83\nG1 X10 E5\n").find("2:8: extrudes a line of 1.203 mm²"),
            std::string::npos);
  EXPECT_EQ(run("M83\nG1 X10 E3\n").moves().size(), 1u);  // 0.722 mm²
  EXPECT_NE(error_of("M83\nM221 S200\nG1 X10 E3\n").find("3:8: extrudes a line of 1.443 mm²"),
            std::string::npos);
  Config thick = machine_frame_config();
  thick.print_head.filament_diameter = 2.85e-3;
  EXPECT_NE(error_of("M83\nG1 X10 E3\n", thick).find("1.914 mm² (3.000 mm of 2.85-mm filament"),
            std::string::npos);
  // A dab (no more than the nozzle's diameter of the widest line) is let be, as by Klipper.
  EXPECT_EQ(run("M83\nG1 X0.1 E0.1\n").moves().size(), 1u);
  EXPECT_NE(error_of("M83\nG1 X0.1 E0.2\n").find("2:9: extrudes a line of 4.811 mm²"), std::string::npos);
  // An arc is judged whole: half a circle of radius 10 mm is 31.4 mm of line.
  EXPECT_GT(run("M83\nG1 X10\nG2 X-10 Y0 I-10 J0 E10\n").moves().size(), 2u);  // 0.766 mm²
  EXPECT_NE(error_of("M83\nG1 X10\nG2 X-10 Y0 I-10 J0 E20\n").find("3:20: extrudes a line of 1.531 mm²"),
            std::string::npos);
  // In place: 50 mm passes, more is refused, pushed or pulled, and a Z move is in place too.
  EXPECT_EQ(run("M83\nG1 E50\nG1 E-50\n").moves().size(), 2u);
  EXPECT_EQ(error_of("M83\nG1 E50.5\n"),
            "2:4: pushes 50.500 mm of filament without moving X or Y: more than "
            "print_head.max_extrude_only_distance (50 mm)");
  EXPECT_NE(error_of("M83\nG1 E-51\n").find("2:4: pulls back 51.000 mm"), std::string::npos);
  EXPECT_NE(error_of("M83\nG1 Z5 E60\n").find("2:7: pushes 60.000 mm"), std::string::npos);
  // A wipe retracts as it moves: judged as a retraction.
  EXPECT_EQ(run("M83\nG1 X10 E-0.8\n").moves().size(), 1u);
  EXPECT_NE(error_of("M83\nG1 X10 E-60\n").find("2:8: pulls back 60.000 mm"), std::string::npos);
  // Absolute E (M82) is judged by the change, not the value.
  EXPECT_EQ(run("M82\nG1 X100 E1\nG1 X200 E2\n").moves().size(), 2u);
}

TEST(Interpreter, LineWithoutCommandIsWarnedAndIgnored) {
  const auto r = run("G1 X1\nX5 Y5\n");
  EXPECT_EQ(r.moves().size(), 1u);
  EXPECT_EQ(r.warnings(), 1u);
}

TEST(Interpreter, PlaceholderWordIsIgnoredWithAWarning) {
  const auto r = run("G1 X5 Y5\nG1 X0 Y{machine_depth}\n");
  expect_at(r.moves()[1], 0, 5, 0);
  ASSERT_EQ(r.warnings(), 1u);
  EXPECT_EQ(r.diagnostics[0].where.column, 7u);
}

TEST(Interpreter, LayersFromSlicerTags) {
  // PrusaSlicer: ;LAYER_CHANGE then ;Z:
  auto r =
      run(";LAYER_CHANGE\n;Z:0.2\nG1 Z0.2\nG1 X100 E1\n;LAYER_CHANGE\n;Z:0.4\nG1 Z.4\nG1 X200 E2\n");
  auto l = r.actions(ActionKind::layer_change);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].index, 0);
  EXPECT_NEAR(l[1].value, 0.4e-3, kEps);
  EXPECT_FALSE(l[1].inferred);
  // Cura: ;LAYER:n
  r = run(";LAYER:-1\nG1 Z0.1\n;LAYER:0\nG1 Z0.2\nG1 X100 E1\n;LAYER:1\nG1 Z0.4\nG1 X200 E2\n");
  l = r.actions(ActionKind::layer_change);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].index, -1);  // a raft layer
  EXPECT_EQ(l[2].index, 1);
  // A number beyond any part's counts on (the fuzzer's: UBSan's float-to-int overflow).
  r = run(";LAYER:3\nG1 Z0.1\n;LAYER:20000000000000000000\nG1 Z0.2\n"
          ";LAYER:-99999999999\nG1 Z0.3\n");
  l = r.actions(ActionKind::layer_change);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[1].index, 4);
  EXPECT_EQ(l[2].index, 5);
  // No tags (Slic3r): from the extrusion heights; travel Z hops do not count.
  r = run("G1 Z0.2\nG1 X100 E1\nG1 Z0.6\nG1 Z0.4\nG1 X200 E2\nG1 X300 E3\n");
  l = r.actions(ActionKind::layer_change);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_TRUE(l[0].inferred);
  EXPECT_NEAR(l[1].value, 0.4e-3, kEps);
  // Feature types.
  const auto f = run(";TYPE:External perimeter\nG1 X1\n").actions(ActionKind::feature);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].text, "External perimeter");
}

TEST(Interpreter, SlicerInfo) {
  const std::string prusa =
      "; generated by PrusaSlicer 2.5.0 on 2026-12-13 at 14:04:09 UTC\nG1 X1\n"
      "; filament used [mm] = 549.43\n; estimated printing time (normal mode) = 1h 10m 31s\n"
      "; prusaslicer_config = begin\n; prusaslicer_config = end\n";
  mmprint::gcode::Reader reader(mmprint::memory_source(prusa), "p.gcode", machine_frame_config());
  while (reader.next()) {
  }
  const auto& info = reader.interpreter().slicer_info();
  EXPECT_EQ(info.generator, "PrusaSlicer 2.5.0");
  EXPECT_NEAR(info.filament.value(), 0.54943, kEps);
  EXPECT_DOUBLE_EQ(info.estimated_time.value(), 3600 + 600 + 31);
  // Cura's elapsed-time comments become progress.
  const auto r = run(";FLAVOR:Marlin\n;TIME:200\nG1 X1\n;TIME_ELAPSED:50\n");
  const auto p = r.actions(ActionKind::progress);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].value, 25);
  EXPECT_DOUBLE_EQ(p[0].value2, 150);
}

TEST(Interpreter, TruncatedFiles) {
  EXPECT_NE(error_of("; generated by PrusaSlicer 2.5.0 on today\nG1 X1\nG1 X2\n")
                .find("3:1: the file ends before '; prusaslicer_config = end'"),
            std::string::npos);
  EXPECT_NE(error_of(";Generated with Cura_SteamEngine 4.13.0\nG1 X1\n").find("truncated"),
            std::string::npos);
  EXPECT_NE(error_of("%\nG1 X1\n").find("closing '%'"), std::string::npos);
  EXPECT_EQ(error_of("%\nG1 X1\n%\nthis is ignored after the program end\n"), "");
  EXPECT_EQ(error_of("G1 X1\nG1 X2 Y"),
            "2:7: the file ends in the middle of a line (truncated?): Y needs a number");
  EXPECT_EQ(error_of("G1 X1\nG1 X").substr(0, 4), "2:4:");
  EXPECT_NE(error_of("G1 X1\nG1 X").find("truncated"), std::string::npos);
  // A last line without a newline that parses is a warning.
  const auto r = run("G1 X1\nG1 X2");
  EXPECT_EQ(r.moves().size(), 2u);
  EXPECT_EQ(r.warnings(), 1u);
  EXPECT_NE(error_of("G1 X1\nG1 X2", machine_frame_config(), true).find("newline"), std::string::npos);
}

TEST(Interpreter, CrlfAndBlankLines) {
  const auto r = run("G21\r\n\r\nG1 X1\r\n\t\r\nG1 X2 ; c\r\n");
  const auto m = r.moves();
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[1].line, 5u);
  EXPECT_EQ(r.warnings(), 0u);
}

// Extruding with the hotend's target unset (no M104/M109 S above 0 before it, or an S0 since)
// is warned at its line, once: a file sliced without its start G-code, or one that turns the
// heater off and goes on.
TEST(Interpreter, ExtrudingColdIsWarnedOnce) {
  const auto cold = [](const std::string& text) {
    std::vector<std::string> where;
    for (const gcode::Diagnostic& d : run(text).diagnostics)
      if (d.key == "cold_extrusion") where.push_back(fmt::format("{}:{}", d.where.line, d.where.column));
    return where;
  };
  EXPECT_EQ(cold("M83\nG1 X10 E0.5\nG1 X20 E0.5\n"), std::vector<std::string>{"2:8"});
  EXPECT_TRUE(cold("M104 S210\nM83\nG1 X10 E0.5\n").empty());
  EXPECT_TRUE(cold("M109 S210\nM83\nG1 X10 E0.5\n").empty());
  EXPECT_TRUE(cold("M83\nG1 X10 E-0.5\nG1 X20\n").empty());  // a retraction is no extrusion
  EXPECT_EQ(cold("M104 S210\nM83\nG1 X10 E0.5\nM104 S0\nG1 E2\n"),
            std::vector<std::string>{"5:4"});
  // An error under --strict, at its place.
  EXPECT_NE(error_of("M83\nG1 X10 E0.5\n", machine_frame_config(), true)
                .find("2:8: extrudes with no hotend temperature set"),
            std::string::npos);
}
