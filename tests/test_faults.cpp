// sim.faults: each fault as the plant suffers it (a wheel's slip, a jammed motor, a dead
// encoder, a push, black frames), and what a print on the simulated robot must then do —
// ride a camera blackout on its odometry, catch a bump with the cameras or pause, pause within
// half a second for a stalled motor or a dead encoder (docs/safety.md).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mmprint/core/config.hpp"
#include "mmprint/core/line_reader.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/runtime/machine.hpp"
#include "mmprint/runtime/plan.hpp"
#include "mmprint/runtime/print.hpp"
#include "mmprint/sim/robot.hpp"
#include "mmprint/sim_camera/sim_frames.hpp"
#include "testing.hpp"

using namespace mmprint;

namespace {

Config with_faults(Config c, const std::string& yaml) {
  const Config f = parse_config("sim:\n  faults:\n" + yaml, "faults.yaml");
  c.sim.faults = f.sim.faults;
  return c;
}

// Sets a board's two bytes (mode 0) and keeps the boards alive while the plant runs.
void run(sim::Robot& r, int board, std::uint8_t one, std::uint8_t two, double seconds) {
  r.board(board).write(0, one);
  r.board(board).write(1, two);
  for (double t = 0; t < seconds - 1e-9; t += 0.01) {
    r.advance(0.01);
    for (int b = 0; b < sim::Robot::kBoards; ++b) r.board(b).read(10);
  }
}

// A 20-mm square, twelve layers, where the nozzle stands (90 s of printing).
std::string square20() {
  std::string g = "G21\nG90\nM83\nM104 S200\nG1 Z0.3 F600\nG1 X-10 Y-10 F3000\n";
  for (int layer = 0; layer < 12; ++layer) {
    g += fmt::format("G1 Z{:.2f} F600\n", 0.3 + 0.2 * layer);
    g += "G1 X10 Y-10 E0.8 F900\nG1 X10 Y10 E0.8\nG1 X-10 Y10 E0.8\nG1 X-10 Y-10 E0.8\n";
  }
  return g;
}

Config here(Config c) {
  c.part.origin = {0.0, -(c.geometry.dbase + c.platform.initial_arm[2]),
                   c.platform.initial_arm[1] + c.geometry.hplat - c.geometry.ee - 0.3e-3};
  return c;
}

struct Printed {
  runtime::PrintReport report;
  std::vector<std::array<double, 11>> truth;  // t, q (6), nozzle (3), e
};

// The square printed on the simulated robot in process, its cameras as print --sim --fast
// has them (or none).
Printed print(const Config& c, bool cameras = true) {
  const std::string text = square20();
  gcode::Reader reader(memory_source(text), "square20.gcode", c);
  runtime::GcodePlan plan(reader, c);
  runtime::PrintOptions o;
  const std::string path = mmprint::testing::temp_path("faults_truth.csv");
  o.truth_log = path;
  if (cameras)
    o.cameras = [&c](const runtime::Machine& m) -> std::unique_ptr<PoseSource> {
      return sim::make_sim_cameras(
          c, [&m] { return Eigen::Vector3d(m.truth()->q.head<3>()); }, true);
    };
  Printed p;
  p.report = runtime::simulate(plan, c, o);
  std::istringstream in(mmprint::testing::read_file(path));
  std::string row;
  std::getline(in, row);
  while (std::getline(in, row)) {
    std::array<double, 11> v{};
    std::stringstream cells(row);
    std::string x;
    for (std::size_t i = 0; i < v.size() && std::getline(cells, x, ','); ++i) v[i] = std::stod(x);
    p.truth.push_back(v);
  }
  return p;
}

// The true nozzle's distance from the square's sides in the horizontal plane [m].
double off_square(const Config& c, const std::array<double, 11>& row) {
  const double x = row[7] - c.part.origin[0], y = row[8] - c.part.origin[1];
  const double h = 0.010;
  const double dx = std::abs(std::abs(x) - h), dy = std::abs(std::abs(y) - h);
  const double along_x = std::max(0.0, std::abs(x) - h), along_y = std::max(0.0, std::abs(y) - h);
  return std::min(std::hypot(dx, along_y), std::hypot(dy, along_x));
}

}  // namespace

TEST(SimFaults, ASlippingWheelLosesItsShareOfTheGround) {
  Config c = default_config();
  c.sim.ideal = 1;
  sim::Robot plain(c);
  run(plain, 0, 160, 160, 3.0);
  sim::Robot slipping(
      with_faults(c, "    - {kind: slip, at: 1, for: 1, wheel: left, fraction: 0.5}\n"));
  run(slipping, 0, 160, 160, 3.0);
  // The motors turn alike; for one second the left wheel's ground motion is half its rim's:
  // the platform turns right by the half-second's travel of a wheel over the track.
  EXPECT_NEAR(slipping.board(0).motor(0).angle(), plain.board(0).motor(0).angle(), 1e-9);
  const double rim = plain.board(0).motor(0).speed() * c.platform.wheel_radius;  // [m/s]
  EXPECT_NEAR(slipping.q()[2], 0.5 * rim * 1.0 / c.platform.track_width,
              0.02 * std::abs(slipping.q()[2]));
  EXPECT_EQ(plain.q()[2], 0.0);
}

TEST(SimFaults, AStalledMotorTurnsNoMoreAndDrawsItsStallCurrent) {
  const Config c = with_faults(default_config(), "    - {kind: stall, at: 1, for: 1, motor: r}\n");
  sim::Robot r(c);
  run(r, 2, 128, 178, 1.0);  // the horizontal leadscrew at +50 steps
  const double before = r.board(2).motor(1).angle();
  EXPECT_GT(r.board(2).motor(1).speed(), 5.0);
  run(r, 2, 128, 178, 0.5);
  EXPECT_NEAR(r.board(2).motor(1).angle(), before, 0.05);  // stopped within a few ms
  EXPECT_EQ(r.board(2).motor(1).speed(), 0.0);
  // The board's regulator drives it to full duty: the stall current (measured 2.6 A).
  EXPECT_GT(r.board(2).motor(1).current(), 0.9 * c.motor.stall_current);
  run(r, 2, 128, 178, 1.0);  // released at 2 s
  EXPECT_GT(r.board(2).motor(1).speed(), 5.0);
}

TEST(SimFaults, ADeadEncoderCountsNoMoreWhileItsMotorTurns) {
  const Config c = with_faults(default_config(), "    - {kind: encoder_dead, at: 1, motor: rot}\n");
  sim::Robot r(c);
  run(r, 1, 148, 128, 1.0);  // the revolute joint's motor at +20 steps
  const std::int32_t frozen = r.board(1).encoder(0);
  const double angle = r.board(1).motor(0).angle();
  run(r, 1, 148, 128, 1.0);
  EXPECT_EQ(r.board(1).encoder(0), frozen);             // `for` 0: for the rest of the run
  EXPECT_GT(r.board(1).motor(0).angle() - angle, 3.0);  // and the motor runs (harder)
}

TEST(SimFaults, ABumpPushesThePlatformAtOnce) {
  Config c = default_config();
  c.sim.ideal = 1;
  sim::Robot r(with_faults(c, "    - {kind: bump, at: 0.5, dx: 0.01, dy: -0.004, dtheta: 0.02}\n"));
  run(r, 0, 128, 128, 0.49);
  EXPECT_EQ(r.q()[0], 0.0);
  run(r, 0, 128, 128, 0.02);
  EXPECT_NEAR(r.q()[0], 0.01, 1e-12);
  EXPECT_NEAR(r.q()[1], -0.004, 1e-12);
  EXPECT_NEAR(r.q()[2], 0.02, 1e-12);
  run(r, 0, 128, 128, 1.0);
  EXPECT_NEAR(r.q()[0], 0.01, 1e-12);  // once
}

TEST(SimFaults, ACameraBlackoutGivesBlackFrames) {
  const Config c = with_faults(default_config(), "    - {kind: camera_blackout, at: 1, for: 2}\n");
  sim::SimFrames frames(c, [] { return Eigen::Vector3d::Zero(); });
  double lit = 0, dark = 0;
  vision::FramePair pair;
  for (double t = 0; t < 4; t += 0.01) {
    if (!frames.next(t, pair)) continue;
    double least = 0, most = 0;
    cv::minMaxLoc(pair.left, &least, &most);
    const double exposed = pair.exposure + c.vision.latency - c.sim.camera.latency;
    if (exposed > 1.05 && exposed < 2.95) dark = std::max(dark, most);
    if (exposed < 0.95 || exposed > 3.05) lit = std::max(lit, most);
  }
  EXPECT_EQ(dark, 0.0);
  EXPECT_GT(lit, 200.0);
}

TEST(SimFaults, AThirtySecondBlackoutRidesOnTheOdometryAndTheCamerasTakeOverAgain) {
  const Config c =
      with_faults(here(default_config()), "    - {kind: camera_blackout, at: 10, for: 30}\n");
  const Printed p = print(c);
  EXPECT_FALSE(p.report.interrupted) << p.report.failure;
  // One gap in the poses fused: the blackout, the cameras back within 2 s of its end
  // (measured: fused again 0.1 s after).
  ASSERT_EQ(p.report.vision_gaps.size(), 1u);
  EXPECT_NEAR(p.report.vision_gaps[0].first, 10.0, 0.2);
  EXPECT_GT(p.report.vision_gaps[0].second, 40.0);
  EXPECT_LT(p.report.vision_gaps[0].second, 42.0);
  // And the print within its tolerance throughout (measured: 0.109 mm RMS, 0.440 mm max).
  EXPECT_LT(p.report.rms, c.print.tolerance_rms);
  EXPECT_LT(p.report.max, c.print.tolerance_max);
}

TEST(SimFaults, ATenMillimetreBumpIsCaughtByTheCamerasOrThePrintPauses) {
  const Config c = with_faults(here(default_config()),
                               "    - {kind: bump, at: 20, dx: 0.01, dy: 0.0, dtheta: 0.02}\n");
  const Printed p = print(c);
  if (p.report.fault) {
    // Paused, the cause named: the following error, laid to the platform's being moved
    // (measured: re-localised 9.9 mm and 19.9 mrad, 0.3 s before; paused at 21.3 s, the
    // cameras' poses refused for control.odometry.relocalise_after first).
    EXPECT_LT(p.report.fault_time, 22.0);
    EXPECT_NE(p.report.failure.find("following error"), std::string::npos) << p.report.failure;
    EXPECT_NE(p.report.failure.find("the cameras re-localised the platform"), std::string::npos)
        << p.report.failure;
    EXPECT_NE(p.report.failure.find("it was moved"), std::string::npos) << p.report.failure;
    return;
  }
  // Or printing on, the nozzle back within tolerance.max within 3 s.
  double worst = 0;
  for (const auto& row : p.truth)
    if (row[0] > 23.0) worst = std::max(worst, off_square(c, row));
  EXPECT_LT(worst, c.print.tolerance_max);
}

TEST(SimFaults, AStalledMotorOrADeadEncoderPausesThePrintWithinHalfASecond) {
  // The horizontal and the revolute joint's motors, each as the square's first layer moves
  // them. Measured: paused 0.18 s after the fault (r, stalled or its encoder dead), 0.32 s and
  // 0.39 s (rot, turning at two or three steps of its byte).
  for (const char* fault : {"stall", "encoder_dead"})
    for (const char* motor : {"r", "rot"}) {
      const Config c =
          with_faults(here(default_config()),
                      fmt::format("    - {{kind: {}, at: 12, for: 5, motor: {}}}\n", fault, motor));
      const Printed p = print(c, false);
      ASSERT_TRUE(p.report.fault) << fault << " " << motor << ": " << p.report.failure;
      EXPECT_LT(p.report.fault_time - 12.0, 0.5) << fault << " " << motor;
      EXPECT_GT(p.report.fault_time, 12.0);
      EXPECT_NE(p.report.failure.find(std::string(motor) == "r" ? "the horizontal leadscrew's motor"
                                                                : "the revolute joint's motor"),
                std::string::npos)
          << p.report.failure;
      EXPECT_NE(p.report.failure.find("its encoder has counted nothing"), std::string::npos)
          << p.report.failure;
    }
}

TEST(SimFaults, AStalledWheelPausesThePrintWithinHalfASecond) {
  // rail600 drives its platform along the rail at the printing speed, its wheels at two or
  // three steps of the byte: the stall is told by the current the board drives into the held
  // motor (measured: paused 0.40 s after it; at a fraction of a step, the speed between two
  // moves, a wheel says too little to be told from a slow one for seconds).
  Config c =
      with_faults(default_config(), "    - {kind: stall, at: 20, for: 5, motor: right_wheel}\n");
  const std::string part = std::string(MMPRINT_SOURCE_DIR) + "/examples/parts/rail600.gcode";
  gcode::Reader reader(open_source(part), part, c);
  runtime::GcodePlan plan(reader, c);
  const runtime::PrintReport r = runtime::simulate(plan, c, {});
  ASSERT_TRUE(r.fault) << r.failure;
  EXPECT_GT(r.fault_time, 20.0);
  EXPECT_LT(r.fault_time - 20.0, 0.5);
  EXPECT_NE(r.failure.find("the right wheel's motor"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("stalled"), std::string::npos) << r.failure;
}

TEST(SimFaults, WithoutFaultsNoMotorIsSilent) {
  // The healthy square, with and without cameras: no motor ever taken for stalled.
  for (const bool cameras : {false, true}) {
    const Printed p = print(here(default_config()), cameras);
    EXPECT_FALSE(p.report.fault) << p.report.failure;
  }
}
