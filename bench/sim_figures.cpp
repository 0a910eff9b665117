// The closed loop's figures on the simulated robot, as README.md quotes them: the bundled cube
// printed where the robot stands and at the default placement, with its cameras and with
// odometry alone, beside the thesis' controllers as published; the thesis' 65-s joint-space
// experiment; the speed of --fast. All with the default flaws and seed, in process (as
// `print --sim --fast`).
//
//   build/bench/sim_figures
// Exit 1 when a figure misses its target (figures.hpp: within 25 % of the figure measured).
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/core/utility.hpp>
#include <string>

#include "figures.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/csv_columns.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/runtime/joint_plan.hpp"
#include "mmprint/runtime/print.hpp"
#include "mmprint/sim_camera/sim_frames.hpp"

#ifndef MMPRINT_SOURCE_DIR
#define MMPRINT_SOURCE_DIR "."
#endif

namespace {

using namespace mmprint;
constexpr double kDeg = 180 / std::numbers::pi;

// The simulated cameras as `print --sim --fast` has them: the images only where the search
// reads.
runtime::PrintOptions with_cameras(const Config& config) {
  runtime::PrintOptions o;
  o.cameras = [&config](const runtime::Machine& m) -> std::unique_ptr<PoseSource> {
    return sim::make_sim_cameras(
        config, [&m] { return Eigen::Vector3d(m.truth()->q.head<3>()); }, true);
  };
  return o;
}

runtime::PrintReport print_part(const std::string& part, const Config& config,
                                runtime::PrintOptions options) {
  gcode::Reader reader(open_source(part), part, config);
  runtime::GcodePlan plan(reader, config, options.thesis_method);
  return runtime::simulate(plan, config, options);
}

// The thesis' experiment, with the cameras as `print --sim --fast` has them; the platform's
// true heading at the end [rad] through `heading`.
runtime::PrintReport thesis_experiment(const Config& config, bool thesis_method, double& heading) {
  const std::string truth =
      (std::filesystem::temp_directory_path() /
       fmt::format("mmprint_sim_figures_{}_{}.csv", ::getpid(), thesis_method))
          .string();
  runtime::JointPlan plan(
      runtime::load_joint_plan(MMPRINT_SOURCE_DIR "/examples/thesis-trajectory.yaml", config),
      config);
  const Config start = runtime::starting_at(config, plan.start());
  runtime::PrintOptions o = with_cameras(start);
  o.thesis_method = thesis_method;
  o.every_period = true;
  o.truth_log = truth;
  const runtime::PrintReport r = runtime::simulate(plan, config, o);
  static constexpr std::array<std::string_view, 1> kTheta = {"theta_q"};
  CsvColumns csv(truth, kTheta, "the truth log");
  std::array<double, 1> row{};
  while (csv.next(row)) heading = row[0];
  std::filesystem::remove(truth);
  return r;
}

}  // namespace

int main() {
  cv::setNumThreads(0);  // one core, as mmprint-vision runs
  try {
    const std::string cube = MMPRINT_SOURCE_DIR "/examples/parts/cube20.gcode";
    const Config here = load_config(MMPRINT_SOURCE_DIR "/examples/robots/print_here.yaml");
    const Config placed = default_config();
    bench::Figures f;

    const runtime::PrintReport seen = print_part(cube, here, with_cameras(here));
    const runtime::PrintReport alone = print_part(cube, here, {});
    runtime::PrintOptions thesis;
    thesis.thesis_method = true;
    const runtime::PrintReport published = print_part(cube, here, thesis);
    f.near("cube20 where it stands, cameras: true nozzle vs plan, RMS", seen.rms * 1e3, 0.20, "mm");
    f.near("cube20 where it stands, odometry alone: RMS", alone.rms * 1e3, 0.21, "mm");
    f.near("cube20 where it stands, the thesis' method as published: RMS", published.rms * 1e3, 8.8,
           "mm");
    // The design target of the comparison (docs/performance.md): ours at most half of it.
    f.at_most("cube20 where it stands: ours against the thesis' method (RMS ratio)",
              alone.rms / published.rms, 0.5, "");

    const runtime::PrintReport placed_alone = print_part(cube, placed, {});
    const runtime::PrintReport placed_seen = print_part(cube, placed, with_cameras(placed));
    f.near("cube20 at the default placement, odometry alone: RMS", placed_alone.rms * 1e3, 1.06,
           "mm");
    // One realisation of a figure that moves with the seed and with frames no eye could tell
    // apart (0.15–0.39 mm over sim.seed 1–4, 2026-12-21; 0.24 before the search's windows and
    // blur changed): where the platform stands and drives while the nozzle extrudes (issue 19
    // point 1), a pose a hair different sends it elsewhere.
    f.near("cube20 at the default placement, cameras: RMS", placed_seen.rms * 1e3, 0.30, "mm");

    double heading = 0, heading_thesis = 0;
    const runtime::PrintReport ours = thesis_experiment(placed, false, heading);
    const runtime::PrintReport theirs = thesis_experiment(placed, true, heading_thesis);
    f.near("thesis' experiment: nozzle vs plan, RMS", ours.rms * 1e3, 0.42, "mm");
    f.near("thesis' experiment, the thesis' method as published: RMS", theirs.rms * 1e3, 42, "mm");
    f.near("thesis' experiment: the platform's heading short of its 10°", 10 - heading * kDeg, 2.4,
           "°");
    f.near("thesis' experiment: the estimate against the truth, heading RMS",
           ours.heading_rms * kDeg, 0.04, "°");
    f.near("thesis' experiment: the estimate against the truth, position RMS", ours.pose_rms * 1e3,
           0.14, "mm");
    fmt::print("(the thesis' method on the cube: {:.3f} mm RMS)\n", published.rms * 1e3);
    return f.report() ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sim_figures: {}\n", e.what());
    return 2;
  }
}
