// The closed loop on the simulated robot: a square printed where the nozzle stands (the
// platform does not move), on an ideal robot and with the default flaws; the true nozzle
// against the plan while extruding, the truth log's columns, and determinism for a seed.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "mmprint/runtime/joint_plan.hpp"
#include "mmprint/control/feedforward.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/runtime/machine.hpp"
#include "mmprint/runtime/print.hpp"
#include "mmprint/runtime/start_move.hpp"
#include "testing.hpp"

using namespace mmprint;

namespace {

// Four layers of a 10-mm square around the nozzle's start (the G-code origin placed so).
std::string square() {
  std::string g = "G21\nG90\nM83\nG1 Z0.3 F600\nG1 X-5 Y-5 F3000\n";
  for (int layer = 0; layer < 4; ++layer) {
    g += fmt::format("G1 Z{:.2f} F600\n", 0.3 + 0.2 * layer);
    g += "G1 X5 Y-5 E0.4 F900\nG1 X5 Y5 E0.4\nG1 X-5 Y5 E0.4\nG1 X-5 Y-5 E0.4\n";
  }
  return g;
}

Config here(const Config& base) {
  Config c = base;
  const double nozzle_y = -(c.geometry.dbase + c.platform.initial_arm[2]);
  c.part.origin = {0.0, nozzle_y,
                   c.platform.initial_arm[1] + c.geometry.hplat - c.geometry.ee - 0.3e-3};
  return c;
}

runtime::PrintReport print(const Config& c, const std::string& truth = "") {
  const std::string text = square();
  gcode::Reader reader(memory_source(text), "square.gcode", c);
  runtime::GcodePlan plan(reader, c);
  runtime::PrintOptions run;
  run.truth_log = truth;
  return runtime::simulate(plan, c, run);
}

}  // namespace

TEST(PrintSim, IdealRobotTracksThePlan) {
  Config c = here(default_config());
  c.sim.ideal = 1;
  c.drive.backlash[0] = c.drive.backlash[1] = c.drive.backlash[2] = 0;  // the host knows it
  const runtime::PrintReport r = print(c);
  EXPECT_GT(r.samples, 100u);
  // What the loop itself leaves (measured 0.105 mm rms, 0.265 mm max): the link's latency,
  // the MD25's speed ramp at the square's corners, the quantised bytes and encoders.
  EXPECT_LT(r.rms, 0.13e-3);
  EXPECT_LT(r.max, 0.33e-3);
  EXPECT_FALSE(r.interrupted);
}

TEST(PrintSim, DefaultFlawsStayWithinAFewTenthsAndAreDeterministic) {
  const Config c = here(default_config());
  const std::string path = mmprint::testing::temp_path("truth.csv");
  const runtime::PrintReport a = print(c, path), b = print(c);
  // Measured 0.139 mm rms, 0.569 mm max: backlash and friction on top of the loop's own.
  EXPECT_LT(a.rms, 0.17e-3);
  EXPECT_LT(a.max, 0.7e-3);
  EXPECT_EQ(a.rms, b.rms);  // the same seed, the same run
  EXPECT_EQ(a.max, b.max);
  // The truth log: the columns scripts rely on, a row per period.
  std::istringstream in(mmprint::testing::read_file(path));
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e");
  std::size_t rows = 0;
  while (std::getline(in, row)) ++rows;
  EXPECT_GT(rows, a.samples);
  std::filesystem::remove(path);
}

// The thesis' 65-s joint-space experiment on the simulated robot: the robot starts where the
// plan does, and the true nozzle stays near the plan's (measured 0.474 mm rms, 2.41 mm max:
// the platform rolls 10 cm and turns 10° on odometry alone).
TEST(PrintSim, ThesisExperimentOnTheSimulator) {
  const Config c = default_config();
  planner::JointTrajectory traj = runtime::load_joint_plan(
      std::string(MMPRINT_SOURCE_DIR) + "/examples/thesis-trajectory.yaml", c);
  runtime::JointPlan plan(std::move(traj), c);
  runtime::PrintOptions run;
  run.every_period = true;
  const runtime::PrintReport r = runtime::simulate(plan, c, run);
  EXPECT_EQ(r.samples, 6500u);  // every period of the 65 s
  EXPECT_LT(r.rms, 0.59e-3);
  EXPECT_LT(r.max, 3.0e-3);
}

// The plant's truth is its own: a robot whose arm is 1 mm longer than its drawing (or whose
// base sits 1 mm further out) prints 1 mm off, and the host — which knows only the drawing —
// cannot see it. (Before the plant had its own kinematics, no error of the host's geometry
// could show in any figure.)
TEST(PrintSim, ATrueArmLongerThanDrawnPrintsThatMuchOff) {
  const Config c = here(default_config());
  const runtime::PrintReport drawn = print(c);
  Config longer = c, wider = c;
  longer.sim.geometry.reach = 1e-3;
  wider.sim.geometry.dbase = 1e-3;
  for (const Config* k : {&longer, &wider}) {
    const runtime::PrintReport r = print(*k);
    // Measured 0.139 mm on the drawing, 1.019 mm with either offset (√(0.139² + 1²) = 1.010:
    // the offset adds to the loop's own error, across it), 0.88 mm more.
    EXPECT_LT(drawn.rms, 0.17e-3);
    EXPECT_GT(r.rms, 0.8e-3);
    EXPECT_LT(r.rms, 1.25e-3);
    EXPECT_GT(r.rms - drawn.rms, 0.7e-3);
  }
}

// A following error pauses the print at once — along its path in 0.1 s, the filament pulled
// back, the nozzle lifted — and, with nobody to resume it (the default operator), stops it as
// a print fault naming the line and the error. The limit is set below what the loop leaves
// (10 µm), so that the alarm trips 0.2 s into the first extruding move.
TEST(PrintSim, AFollowingErrorPausesLiftsRetractsAndStopsUnattended) {
  Config c = here(default_config());
  c.print.max_following_error = 10e-6;
  const std::string path = mmprint::testing::temp_path("fault_truth.csv");
  const runtime::PrintReport r = print(c, path);
  EXPECT_TRUE(r.fault);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.failure.rfind("following error at line 7: the nozzle ", 0), 0u) << r.failure;
  EXPECT_NE(r.failure.find("(print.max_following_error 0.01 mm); the most of it "),
            std::string::npos)
      << r.failure;
  // The truth: extruding from the first move's start, the nozzle at z = 0.3 mm; at the end it
  // stands pause_lift above that, the filament pause_retract below the most it was pushed.
  std::istringstream in(mmprint::testing::read_file(path));
  std::string row;
  std::getline(in, row);
  double e_max = -1e9, last_z = 0, last_e = 0, t_end = 0, t_first = -1, e_first = -1;
  std::vector<double> v;
  while (std::getline(in, row)) {
    v.clear();
    std::stringstream cells(row);
    for (std::string x; std::getline(cells, x, ',');) v.push_back(std::stod(x));
    t_end = v[0];
    if (e_first < 0) e_first = v[10];
    if (t_first < 0 && v[10] > e_first) t_first = v[0];  // the first step pushed
    last_z = v[9];
    last_e = v[10];
    e_max = std::max(e_max, last_e);
  }
  const double z_print = c.part.origin[2] + 0.3e-3;
  EXPECT_NEAR(last_z - z_print, c.print.pause_lift, 0.3e-3) << last_z;
  EXPECT_NEAR(e_max - last_e, 1e3 * c.print.pause_retract, 0.05) << e_max << " " << last_e;
  // Tripped 0.2 s into the plan's extruding, stopped along the path in 0.1 s, lifted at
  // 10 mm/s in 0.5 s: the truth's last row 0.8 s after the extruding began, the first step
  // pushed a little after that (measured: 0.66 s from it).
  EXPECT_GT(t_first, 0);
  EXPECT_NEAR(t_end - t_first, 0.66, 0.1);
  std::filesystem::remove(path);
}

// A plan that starts elsewhere than the robot stands: the robot is brought to its start
// first — link_moves.yaml starts with the nozzle 45 mm higher and, here, the platform 0.2 m
// ahead and turned — and then tracks it as well as a robot that stood there (the plan's own
// periods judged alone). Without the move the plan's first periods were 16.5 mm off. A start
// beyond print.max_start_drive is refused, naming the distance.
TEST(PrintSim, TheRobotIsBroughtToThePlansStart) {
  const std::string yaml = std::string(MMPRINT_SOURCE_DIR) + "/tests/parts/link_moves.yaml";
  Config c = default_config();
  const auto run = [&](const Config& robot, bool move_expected) {
    planner::JointTrajectory traj = runtime::load_joint_plan(yaml, c);
    runtime::JointPlan plan(std::move(traj), c);
    runtime::MachineOptions m;
    m.fast = true;
    const runtime::Operator op;
    const std::unique_ptr<runtime::Machine> machine = runtime::make_machine(robot, m, op);
    runtime::PrintOptions o;
    o.every_period = true;
    EXPECT_EQ(runtime::StartMove::needed(control::Feedforward::initial_q(robot), plan.start()),
              move_expected);
    return runtime::print(plan, *machine, robot, o, op);
  };
  planner::JointTrajectory traj = runtime::load_joint_plan(yaml, c);
  const kinematics::Q start = traj.at(0);
  const runtime::PrintReport there = run(runtime::starting_at(c, start), false);
  Config away = runtime::starting_at(c, start);
  away.platform.initial_pose = {-0.2, 0.05, 0.3};
  away.platform.initial_arm = c.platform.initial_arm;  // z_q 5 mm, the plan's 50 mm
  const runtime::PrintReport moved = run(away, true);
  EXPECT_FALSE(moved.interrupted) << moved.failure;
  EXPECT_EQ(moved.samples, there.samples);  // the plan's periods: the move is not the job's
  EXPECT_GT(moved.duration, there.duration + 3);
  // Measured: stood there 0.793 mm RMS, 2.401 mm max; brought there 0.936 and 3.081 (the
  // platform's odometry after a 0.2-m drive and two turns).
  EXPECT_LT(moved.rms, 1.25 * there.rms) << moved.rms << " against " << there.rms;
  EXPECT_LT(moved.max, 1.35 * there.max) << moved.max << " against " << there.max;
  Config far = away;
  far.platform.initial_pose = {-1.5, 0, 0};
  EXPECT_THROW(
      {
        try {
          run(far, true);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("the plan starts 1.500 m from where the robot "
                                               "stands"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
}
