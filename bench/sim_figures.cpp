// The closed loop's figures (issue 5): a bundled part printed on the simulated robot with the
// default flaws and odometry only, side by side in one run with the same seed — mmprint's
// default method against the thesis' controllers as published — and the speed of --fast.
//
//   build/bench/sim_figures [PART.gcode] [CONFIG.yaml]
// (defaults: examples/parts/cube20.gcode, examples/robots/print_here.yaml)
// Targets: ours ≤ 0.3 mm RMS and ≤ 1.0 mm max while extruding, at most half the thesis
// method's RMS, ≥ 100× real time. Exit 1 when a target is missed.
#include <fmt/format.h>

#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/print.hpp"

#ifndef MMPRINT_SOURCE_DIR
#define MMPRINT_SOURCE_DIR "."
#endif

int main(int argc, char** argv) {
  using namespace mmprint;
  const std::string part = argc > 1 ? argv[1] : MMPRINT_SOURCE_DIR "/examples/parts/cube20.gcode";
  const std::string cfg = argc > 2 ? argv[2] : MMPRINT_SOURCE_DIR "/examples/robots/print_here.yaml";
  try {
    const Config config = load_config(cfg);
    host::PrintReport r[2];
    for (int k = 0; k < 2; ++k) {
      gcode::Reader reader(gcode::open_source(part), part, config);
      host::PrintRun run;
      run.fast = true;
      run.thesis_method = k == 1;
      r[k] = host::print_on_sim(reader, config, run);
    }
    fmt::print("{} with {}, seed {}, odometry only\n", part, cfg, config.sim.seed);
    fmt::print("{:<22} {:>10} {:>10} {:>10} {:>14}\n", "method", "rms [mm]", "p95 [mm]",
               "max [mm]", "speed");
    const char* names[2] = {"mmprint (default)", "thesis, as published"};
    for (int k = 0; k < 2; ++k)
      fmt::print("{:<22} {:>10.3f} {:>10.3f} {:>10.3f} {:>12.0f}×\n", names[k], r[k].rms * 1e3,
                 r[k].p95 * 1e3, r[k].max * 1e3, r[k].duration / r[k].wall);
    const bool ok = r[0].rms <= 0.3e-3 && r[0].max <= 1.0e-3 && r[0].rms <= 0.5 * r[1].rms &&
                    r[0].duration / r[0].wall >= 100;
    fmt::print("targets (rms ≤ 0.3 mm, max ≤ 1.0 mm, ≤ ½ the thesis' rms, ≥ 100×): {}\n",
               ok ? "met" : "NOT met");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sim_figures: {}\n", e.what());
    return 2;
  }
}
