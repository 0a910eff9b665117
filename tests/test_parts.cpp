// Real slicer output, read end to end: no warnings, the slicer's own figures reproduced.
#include <gtest/gtest.h>

#include <filesystem>

#include "mmprint/runtime/job_stats.hpp"
#include "testing.hpp"

namespace fs = std::filesystem;
using namespace mmprint;

namespace {

struct Summary {
  runtime::JobStats stats;
  gcode::SlicerInfo info;
  std::size_t warnings = 0;
};

Summary read_part(const fs::path& path) {
  Summary s;
  gcode::Options o;
  o.on_diagnostic = [&s](const gcode::Diagnostic& d) {
    s.warnings += d.severity == gcode::Diagnostic::Severity::warning;
  };
  gcode::Reader reader(open_source(path.string()), path.string(), default_config(), o);
  while (const gcode::Item* it = reader.next()) {
    if (it->type == gcode::Item::Type::move) {
      s.stats.add(it->move);
    } else {
      s.stats.add(it->action);
    }
  }
  s.stats.time.finish();
  s.info = reader.interpreter().slicer_info();
  return s;
}

struct Part {
  const char* path;  // below the source tree
  const char* generator;
  int layers;
  double top_z;  // [m] highest extrusion
  std::size_t warnings;
};

}  // namespace

TEST(RealParts, SlicedBySlicersOfDebian12) {
  const Part parts[] = {
      {"examples/parts/cube20.gcode", "PrusaSlicer 2.5.0", 67, 20.1e-3, 0},
      {"tests/parts/cube20_slic3r.gcode", "Slic3r 1.3.0", 67, 20.15e-3, 0},
      {"tests/parts/ring_prusa_fwretract.gcode", "PrusaSlicer 2.5.0", 12, 3.1e-3, 0},
      // CuraEngine alone leaves "Y{machine_depth}" in the Ender 3's end G-code: one warning.
      {"tests/parts/cube20_cura.gcode", "Cura_SteamEngine 4.13.0", 100, 20.1e-3, 1},
  };
  for (const Part& p : parts) {
    SCOPED_TRACE(p.path);
    const Summary s = read_part(fs::path(MMPRINT_SOURCE_DIR) / p.path);
    EXPECT_EQ(s.warnings, p.warnings);
    EXPECT_EQ(s.info.generator, p.generator);
    EXPECT_EQ(s.stats.layers(), p.layers);
    EXPECT_NEAR(s.stats.box_max.z(), p.top_z, 1e-12);
    // The slicer's filament figure leaves out the final retraction: within 0.5 %. (CuraEngine
    // alone writes placeholders for its figures; the Cura application fills them in.)
    if (s.info.filament) {
      EXPECT_NEAR(s.stats.filament_net, *s.info.filament, 5e-3 * *s.info.filament);
    }
    // The first print-time estimate lies between its bounds and near the slicer's.
    EXPECT_LE(s.stats.time.lower(), s.stats.time.estimate());
    EXPECT_LE(s.stats.time.estimate(), s.stats.time.upper());
    if (s.info.estimated_time) {
      EXPECT_NEAR(s.stats.time.estimate(), *s.info.estimated_time, 0.15 * *s.info.estimated_time);
    }
    std::printf("%s: %d layers, %.1f mm filament (slicer %.1f), time %.0f s (slicer %s)\n", p.path,
                p.layers, s.stats.filament_net * 1e3, s.info.filament.value_or(0) * 1e3,
                s.stats.time.estimate(),
                s.info.estimated_time ? std::to_string(*s.info.estimated_time).c_str() : "-");
  }
}

// The shared parts of the project's steering repository, when they are beside the checkout.
TEST(RealParts, SharedTubes) {
  const fs::path dir = fs::path(MMPRINT_SOURCE_DIR) / ".." / "shared" / "parts";
  if (!fs::exists(dir)) GTEST_SKIP() << "no " << dir;
  int seen = 0;
  for (const char* name : {"tube_prusa.gcode", "tube_slic3r.gcode", "tube_cura.gcode"}) {
    if (!fs::exists(dir / name)) continue;
    SCOPED_TRACE(name);
    const Summary s = read_part(dir / name);
    EXPECT_EQ(s.stats.layers(), 40);
    EXPECT_NEAR(s.stats.box_max.z(), 9.95e-3, 1e-12);
    EXPECT_GT(s.stats.filament_net, 0.4);
    ++seen;
  }
  EXPECT_GT(seen, 0);
}
