#include "mmprint/runtime/resume.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mmprint/core/atomic_file.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"

namespace mmprint::runtime {

std::string resume_path(const std::string& gcode) { return gcode + ".resume"; }

void write_resume(const std::string& path, const std::string& gcode, const ResumePoint& p) {
  AtomicFile out(path, {gcode});
  out.write(fmt::format(
      "# mmprint resume state: `mmprint print FILE --resume` goes on from here\n"
      "file: \"{}\"\nline: {}\nlayer: {}\nnozzle: [{:.6f}, {:.6f}, {:.6f}]   # [mm] world\n"
      "e: {:.6f}   # [mm] of filament, the file's cumulative count\n",
      std::filesystem::path(gcode).filename().string(), p.line, p.layer,
      units::m_to_mm(p.nozzle.x()), units::m_to_mm(p.nozzle.y()), units::m_to_mm(p.nozzle.z()),
      units::m_to_mm(p.e)));
  out.commit();
}

ResumePoint read_resume(const std::string& path, const std::string& gcode) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the resume state");
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().size() > 4096) throw InputError({path, 0, 0}, "is not a resume state (too large)");
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError({path, static_cast<std::uint64_t>(e.mark.line + 1),
                      static_cast<std::uint32_t>(e.mark.column + 1)},
                     e.msg);
  }
  if (!root.IsMap()) throw InputError({path, 1, 1}, "is not a resume state (expected a mapping)");
  const auto where = [&](const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    return SourceLocation{path, static_cast<std::uint64_t>(std::max(0, m.line) + 1),
                          static_cast<std::uint32_t>(std::max(0, m.column) + 1)};
  };
  const auto number = [&](const char* key, const YAML::Node& n) {
    if (!n.IsDefined()) throw InputError({path, 0, 0}, fmt::format("has no {}", key));
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where(n), fmt::format("{}: expected a number", key));
    }
    if (!std::isfinite(v)) throw InputError(where(n), fmt::format("{}: must be finite", key));
    return v;
  };
  ResumePoint p;
  const YAML::Node file = root["file"];
  if (!file.IsDefined() || !file.IsScalar()) throw InputError({path, 0, 0}, "has no file");
  const std::string mine = std::filesystem::path(gcode).filename().string();
  if (file.Scalar() != mine)
    throw InputError(where(file),
                     fmt::format("is the state of '{}', not of '{}'", file.Scalar(), mine));
  const double line = number("line", root["line"]);
  if (line < 1 || line > 1e15 || line != std::floor(line))
    throw InputError(where(root["line"]), "line: expected a line number (1 or more)");
  p.line = static_cast<std::uint64_t>(line);
  p.layer = static_cast<int>(std::clamp(number("layer", root["layer"]), 0.0, 1e9));
  const YAML::Node nozzle = root["nozzle"];
  if (!nozzle.IsSequence() || nozzle.size() != 3)
    throw InputError(nozzle.IsDefined() ? where(nozzle) : SourceLocation{path, 0, 0},
                     "nozzle: expected [x, y, z] in mm");
  for (int i = 0; i < 3; ++i) {
    const double v = number("nozzle", nozzle[i]);
    if (std::abs(v) > 1e8) throw InputError(where(nozzle[i]), "nozzle: beyond 100 km");
    p.nozzle[i] = units::mm_to_m(v);
  }
  const double e = number("e", root["e"]);
  if (std::abs(e) > 1e9) throw InputError(where(root["e"]), "e: beyond 1 000 km of filament");
  p.e = units::mm_to_m(e);
  return p;
}

}  // namespace mmprint::runtime
