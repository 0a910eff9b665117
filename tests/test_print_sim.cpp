// The closed loop on the simulated robot: a square printed where the nozzle stands (the
// platform does not move), on an ideal robot and with the default flaws; the true nozzle
// against the plan while extruding, the truth log's columns, and determinism for a seed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>
#include <sstream>

#include "mmprint/host/joint_plan.hpp"
#include "mmprint/host/print.hpp"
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
  c.part.origin = {0.0, nozzle_y, c.platform.initial_arm[1] + c.geometry.hplat - c.geometry.ee - 0.3e-3};
  return c;
}

host::PrintReport print(const Config& c, const std::string& truth = "") {
  const std::string text = square();
  gcode::Reader reader(gcode::memory_source(text), "square.gcode", c);
  host::PrintRun run;
  run.fast = true;
  run.truth_log = truth;
  return host::print_on_sim(reader, c, run);
}

}  // namespace

TEST(PrintSim, IdealRobotTracksThePlan) {
  Config c = here(default_config());
  c.sim.ideal = 1;
  c.drive.backlash[0] = c.drive.backlash[1] = c.drive.backlash[2] = 0;  // the host knows it
  const host::PrintReport r = print(c);
  EXPECT_GT(r.extruding_samples, 100u);
  // What the loop itself leaves (measured 0.12 mm rms, 0.25 mm max): the link's latency, the
  // MD25's speed ramp at the square's corners, the quantised bytes and encoders.
  EXPECT_LT(r.rms, 0.2e-3);
  EXPECT_LT(r.max, 0.5e-3);
  EXPECT_FALSE(r.interrupted);
}

TEST(PrintSim, DefaultFlawsStayWithinAFewTenthsAndAreDeterministic) {
  const Config c = here(default_config());
  const std::string path = (std::filesystem::temp_directory_path() / "mmprint_test_truth.csv").string();
  const host::PrintReport a = print(c, path), b = print(c);
  // Measured 0.14 mm rms, 0.51 mm max: backlash and friction on top of the loop's own.
  EXPECT_LT(a.rms, 0.25e-3);
  EXPECT_LT(a.max, 1.0e-3);
  EXPECT_EQ(a.rms, b.rms);  // the same seed, the same run
  EXPECT_EQ(a.max, b.max);
  // The truth log: the columns of DESIGN.md, a row per period.
  std::istringstream in(mmprint::testing::read_file(path));
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e");
  std::size_t rows = 0;
  while (std::getline(in, row)) ++rows;
  EXPECT_GT(rows, a.extruding_samples);
  std::filesystem::remove(path);
}

// The thesis' 65-s joint-space experiment on the simulated robot: the robot starts where the
// plan does, and the true nozzle stays near the plan's (measured 0.57 mm rms: the platform
// rolls 10 cm and turns 10° on odometry alone).
TEST(PrintSim, ThesisExperimentOnTheSimulator) {
  const Config c = default_config();
  planner::JointTrajectory traj =
      host::load_joint_plan(std::string(MMPRINT_SOURCE_DIR) + "/examples/thesis-trajectory.yaml", c);
  host::PrintRun run;
  const host::PrintReport r = host::print_joints_on_sim(traj, c, run);
  EXPECT_EQ(r.extruding_samples, 6500u);  // every period of the 65 s
  EXPECT_LT(r.rms, 1.0e-3);
  EXPECT_LT(r.max, 4.0e-3);
}
