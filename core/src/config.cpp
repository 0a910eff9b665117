#include "mmprint/core/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "mmprint/core/error.hpp"

namespace mmprint {

MotionLimits Config::default_motion_limits() {
  // Assumed until the robot model bounds them by its joints: a nozzle speed a differential
  // drive platform with EMG30 wheels keeps with margin (170 rpm on 50 mm wheels is 0.9 m/s),
  // a leadscrew-limited Z, and Marlin's defaults for the extruder and the junction deviation.
  MotionLimits m;
  m.max_velocity_xy = 0.15;
  m.max_velocity_z = 0.008;
  m.max_velocity_e = 0.12;
  m.max_accel_xy = 1.5;
  m.max_accel_z = 0.2;
  m.max_accel_e = 5.0;
  m.accel_print = 1.0;
  m.accel_travel = 1.25;
  m.accel_retract = 5.0;
  m.junction_deviation = 0.013e-3;
  m.min_feed_print = 0.0;
  m.min_feed_travel = 0.0;
  return m;
}

Config default_config() { return Config{}; }

namespace {

// One key of the configuration: where it lives in Config, its unit, its range, its meaning.
struct Field {
  const char* key;  // dotted path, e.g. "gcode.arc_tolerance"
  int count;        // 1 = scalar, 2 = [a, b], 3 = [x, y, z]
  bool integer;
  double lo, hi;  // allowed range of every element
  bool lo_open;   // lo itself is not allowed (strictly positive values)
  const char* unit;
  const char* doc;
  double* (*at)(Config&);             // a double field (null for an integer field)
  int* (*at_int)(Config&) = nullptr;  // an integer field
};

#define MM_AT(expr) [](Config& c) -> double* { return &(expr); }

const std::vector<Field>& schema() {
  static const std::vector<Field> fields = {
      {"part.origin", 3, false, -1e6, 1e6, false, "m", "where the G-code origin lands in the world",
       MM_AT(c.part.origin[0])},
      {"part.yaw", 1, false, -10.0, 10.0, false, "rad", "rotation of the part about world Z",
       MM_AT(c.part.yaw)},
      {"gcode.arc_tolerance", 1, false, 0.0, 1e-3, true, "m",
       "largest sagitta of the chords that replace a G2/G3 arc", MM_AT(c.gcode.arc_tolerance)},
      {"gcode.default_feed", 1, false, 0.0, 10.0, true, "m/s",
       "feed before the file's first F word", MM_AT(c.gcode.default_feed)},
      {"gcode.extruders", 1, true, 1, 16, false, "1", "number of tools, T0..T(n-1)", nullptr,
       [](Config& c) -> int* { return &c.gcode.extruders; }},
      {"gcode.max_coordinate", 1, false, 0.0, 1e6, true, "m",
       "a coordinate beyond this is refused as absurd", MM_AT(c.gcode.max_coordinate)},
      {"gcode.max_hotend_temperature", 1, false, 0.0, 1000.0, true, "degC",
       "hotend targets above this are refused", MM_AT(c.gcode.max_hotend_temperature)},
      {"gcode.max_bed_temperature", 1, false, 0.0, 1000.0, true, "degC",
       "bed targets above this are refused", MM_AT(c.gcode.max_bed_temperature)},
      {"gcode.retraction.length", 1, false, 0.0, 0.1, false, "m",
       "filament pulled back by G10 (M207 S)", MM_AT(c.gcode.retraction.length)},
      {"gcode.retraction.speed", 1, false, 0.0, 1.0, true, "m/s", "filament speed of G10 (M207 F)",
       MM_AT(c.gcode.retraction.speed)},
      {"gcode.retraction.zlift", 1, false, 0.0, 0.1, false, "m",
       "nozzle lift of G10, undone by G11 (M207 Z)", MM_AT(c.gcode.retraction.zlift)},
      {"gcode.retraction.unretract_extra", 1, false, -0.1, 0.1, false, "m",
       "extra filament pushed by G11 (M208 S)", MM_AT(c.gcode.retraction.unretract_extra)},
      {"gcode.retraction.unretract_speed", 1, false, 0.0, 1.0, true, "m/s",
       "filament speed of G11 (M208 F)", MM_AT(c.gcode.retraction.unretract_speed)},
      {"gcode.retraction.swap_length", 1, false, 0.0, 0.5, false, "m",
       "filament pulled back by G10 S1 (tool swap)", MM_AT(c.gcode.retraction.swap_length)},
      {"motion.max_velocity.xy", 1, false, 0.0, 10.0, true, "m/s",
       "nozzle speed in the horizontal plane; M203 X/Y are capped here",
       MM_AT(c.motion.max_velocity_xy)},
      {"motion.max_velocity.z", 1, false, 0.0, 10.0, true, "m/s",
       "nozzle vertical speed; M203 Z is capped here", MM_AT(c.motion.max_velocity_z)},
      {"motion.max_velocity.e", 1, false, 0.0, 10.0, true, "m/s",
       "filament speed; M203 E is capped here", MM_AT(c.motion.max_velocity_e)},
      {"motion.max_acceleration.xy", 1, false, 0.0, 100.0, true, "m/s^2",
       "horizontal nozzle acceleration; M201 X/Y and M204 are capped here",
       MM_AT(c.motion.max_accel_xy)},
      {"motion.max_acceleration.z", 1, false, 0.0, 100.0, true, "m/s^2",
       "vertical nozzle acceleration; M201 Z is capped here", MM_AT(c.motion.max_accel_z)},
      {"motion.max_acceleration.e", 1, false, 0.0, 1000.0, true, "m/s^2",
       "filament acceleration; M201 E and M204 R are capped here", MM_AT(c.motion.max_accel_e)},
      {"motion.acceleration.print", 1, false, 0.0, 100.0, true, "m/s^2",
       "acceleration of extruding moves until M204 P", MM_AT(c.motion.accel_print)},
      {"motion.acceleration.travel", 1, false, 0.0, 100.0, true, "m/s^2",
       "acceleration of travel moves until M204 T", MM_AT(c.motion.accel_travel)},
      {"motion.acceleration.retract", 1, false, 0.0, 1000.0, true, "m/s^2",
       "filament acceleration of retractions until M204 R", MM_AT(c.motion.accel_retract)},
      {"motion.junction_deviation", 1, false, 0.0, 0.01, false, "m",
       "corner speed model (Marlin/Klipper); M205 J is capped here",
       MM_AT(c.motion.junction_deviation)},
      {"motion.min_feed.print", 1, false, 0.0, 1.0, false, "m/s", "slowest extruding feed (M205 S)",
       MM_AT(c.motion.min_feed_print)},
      {"motion.min_feed.travel", 1, false, 0.0, 1.0, false, "m/s", "slowest travel feed (M205 T)",
       MM_AT(c.motion.min_feed_travel)},
  };
  return fields;
}

#undef MM_AT

SourceLocation mark_of(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, static_cast<std::uint64_t>(m.line + 1), static_cast<std::uint32_t>(m.column + 1)};
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return fmt::format("'{}'", n.Scalar());
  if (n.IsSequence()) return fmt::format("a list of {}", n.size());
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

double read_number(const YAML::Node& n, const Field& f, const std::string& file) {
  double v = 0.0;
  bool ok = n.IsScalar();
  if (ok) {
    const std::string& s = n.Scalar();
    // yaml-cpp converts "true"/"yes" to no double, but it does accept ".nan"/".inf".
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
    if (ok && (s == "true" || s == "false")) ok = false;
  }
  if (!ok) {
    throw ConfigError(
        mark_of(n, file), f.key,
        fmt::format("expected {}, got {}", f.integer ? "an integer" : "a number", describe(n)));
  }
  if (!std::isfinite(v))
    throw ConfigError(mark_of(n, file), f.key, fmt::format("must be finite, got {}", describe(n)));
  if (f.integer && v != std::floor(v))
    throw ConfigError(mark_of(n, file), f.key,
                      fmt::format("expected an integer, got {}", describe(n)));
  const bool below = f.lo_open ? v <= f.lo : v < f.lo;
  if (below || v > f.hi) {
    throw ConfigError(mark_of(n, file), f.key,
                      fmt::format("{} [{}] is out of range: must be {} {} and <= {}", n.Scalar(),
                                  f.unit, f.lo_open ? ">" : ">=", f.lo, f.hi));
  }
  return v;
}

// Recursively checks a mapping against the schema prefixes; reports the first unknown key.
void check_keys(const YAML::Node& map, const std::string& prefix, const std::string& file,
                const std::set<std::string>& leaves, const std::set<std::string>& sections) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(mark_of(it->first, file), prefix.empty() ? "(top level)" : prefix,
                        fmt::format("keys must be plain names, got {}", describe(it->first)));
    const std::string name = it->first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (leaves.count(key)) continue;
    if (sections.count(key)) {
      if (!it->second.IsMap())
        throw ConfigError(mark_of(it->second, file), key,
                          fmt::format("expected a mapping, got {}", describe(it->second)));
      check_keys(it->second, key, file, leaves, sections);
      continue;
    }
    std::string known;
    for (const auto& s : sections)
      if ((prefix.empty() && s.find('.') == std::string::npos) ||
          (!prefix.empty() && s.rfind(prefix + ".", 0) == 0 &&
           s.find('.', prefix.size() + 1) == std::string::npos))
        known += (known.empty() ? "" : ", ") + s.substr(prefix.empty() ? 0 : prefix.size() + 1);
    for (const auto& l : leaves)
      if (!prefix.empty() && l.rfind(prefix + ".", 0) == 0 &&
          l.find('.', prefix.size() + 1) == std::string::npos)
        known += (known.empty() ? "" : ", ") + l.substr(prefix.size() + 1);
    throw ConfigError(mark_of(it->first, file), key,
                      fmt::format("unknown key (known here: {})", known));
  }
}

// The node at a dotted path, or an undefined node. Const access never inserts keys.
YAML::Node find(const YAML::Node& node, std::string_view dotted) {
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const std::size_t dot = dotted.find('.');
  const std::string head(dotted.substr(0, dot));
  const YAML::Node child = node[head];
  if (!child.IsDefined() || dot == std::string_view::npos) return child;
  return find(child, dotted.substr(dot + 1));
}

}  // namespace

namespace {
Config parse_config_unchecked(std::string_view yaml_text, const std::string& name);
}

Config parse_config(std::string_view yaml_text, const std::string& name) {
  try {
    return parse_config_unchecked(yaml_text, name);
  } catch (const YAML::Exception& e) {  // anything yaml-cpp throws that the checks missed
    throw ConfigError({name, static_cast<std::uint64_t>(e.mark.line + 1),
                       static_cast<std::uint32_t>(e.mark.column + 1)},
                      "(yaml)", e.msg);
  }
}

namespace {
Config parse_config_unchecked(std::string_view yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw ConfigError({name, static_cast<std::uint64_t>(e.mark.line + 1),
                       static_cast<std::uint32_t>(e.mark.column + 1)},
                      "(syntax)", e.msg);
  }
  Config cfg = default_config();
  if (root.IsNull()) return cfg;  // an empty file: all defaults
  if (!root.IsMap())
    throw ConfigError(mark_of(root, name), "(top level)",
                      fmt::format("expected a mapping of sections, got {}", describe(root)));

  std::set<std::string> leaves, sections;
  for (const Field& f : schema()) {
    leaves.insert(f.key);
    std::string k = f.key;
    for (std::size_t dot = k.rfind('.'); dot != std::string::npos; dot = k.rfind('.')) {
      k.resize(dot);
      sections.insert(k);
    }
  }
  check_keys(root, "", name, leaves, sections);

  for (const Field& f : schema()) {
    const YAML::Node n = find(root, f.key);
    if (!n.IsDefined() || n.IsNull()) continue;
    if (f.at_int) {
      *f.at_int(cfg) = static_cast<int>(read_number(n, f, name));
      continue;
    }
    double* dst = f.at(cfg);
    if (f.count == 1) {
      *dst = read_number(n, f, name);
    } else {
      if (!n.IsSequence() || static_cast<int>(n.size()) != f.count)
        throw ConfigError(
            mark_of(n, name), f.key,
            fmt::format("expected a list of {} numbers, got {}", f.count, describe(n)));
      for (int i = 0; i < f.count; ++i) dst[i] = read_number(n[i], f, name);
    }
  }
  try {
    validate(cfg);
  } catch (const ConfigError& e) {
    throw ConfigError({name, 0, 0}, e.key(), e.message());
  }
  return cfg;
}
}  // namespace

Config load_config(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError({file.string(), 0, 0}, "(file)", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), file.string());
}

void validate(const Config& c) {
  const auto fail = [](const char* key, std::string msg) {
    throw ConfigError({}, key, std::move(msg));
  };
  const MotionLimits& m = c.motion;
  if (m.accel_print > m.max_accel_xy)
    fail("motion.acceleration.print",
         fmt::format("{} m/s^2 exceeds motion.max_acceleration.xy ({} m/s^2)", m.accel_print,
                     m.max_accel_xy));
  if (m.accel_travel > m.max_accel_xy)
    fail("motion.acceleration.travel",
         fmt::format("{} m/s^2 exceeds motion.max_acceleration.xy ({} m/s^2)", m.accel_travel,
                     m.max_accel_xy));
  if (m.accel_retract > m.max_accel_e)
    fail("motion.acceleration.retract",
         fmt::format("{} m/s^2 exceeds motion.max_acceleration.e ({} m/s^2)", m.accel_retract,
                     m.max_accel_e));
  if (m.min_feed_print > m.max_velocity_xy)
    fail("motion.min_feed.print", "exceeds motion.max_velocity.xy");
  if (m.min_feed_travel > m.max_velocity_xy)
    fail("motion.min_feed.travel", "exceeds motion.max_velocity.xy");
  if (c.gcode.default_feed > m.max_velocity_xy)
    fail("gcode.default_feed", fmt::format("{} m/s exceeds motion.max_velocity.xy ({} m/s)",
                                           c.gcode.default_feed, m.max_velocity_xy));
  if (c.gcode.retraction.speed > m.max_velocity_e)
    fail("gcode.retraction.speed", "exceeds motion.max_velocity.e");
  if (c.gcode.retraction.unretract_speed > m.max_velocity_e)
    fail("gcode.retraction.unretract_speed", "exceeds motion.max_velocity.e");
  if (c.gcode.retraction.length + c.gcode.retraction.unretract_extra < 0)
    fail("gcode.retraction.unretract_extra", "would pull back more filament than G10 retracts");
}

namespace {

// Shortest exact decimal, always with a '.' so that YAML 1.1 readers (PyYAML) see a float.
std::string yaml_number(double v, bool integer) {
  if (integer) return fmt::format("{}", static_cast<long long>(v));
  std::string s = fmt::format("{}", v + 0.0);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  const std::size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

}  // namespace

std::string to_yaml(const Config& config) {
  Config c = config;
  std::string out =
      "# mmprint effective configuration (SI units: m, s, rad, degC).\n"
      "# Every key may be given in a --config file; absent keys keep these values.\n";
  std::vector<std::string> open;  // the sections currently open
  for (const Field& f : schema()) {
    std::vector<std::string> path;
    std::string k = f.key;
    for (std::size_t pos = 0;;) {
      const std::size_t dot = k.find('.', pos);
      path.push_back(k.substr(pos, dot == std::string::npos ? k.npos : dot - pos));
      if (dot == std::string::npos) break;
      pos = dot + 1;
    }
    std::size_t common = 0;
    while (common < open.size() && common + 1 < path.size() && open[common] == path[common])
      ++common;
    open.resize(common);
    for (std::size_t d = common; d + 1 < path.size(); ++d) {
      out += fmt::format("{:{}}{}:\n", "", 2 * d, path[d]);
      open.push_back(path[d]);
    }
    std::string value;
    if (f.at_int) {
      value = fmt::format("{}", *f.at_int(c));
    } else if (const double* v = f.at(c); f.count == 1) {
      value = yaml_number(*v, f.integer);
    } else {
      value = "[";
      for (int i = 0; i < f.count; ++i) value += (i ? ", " : "") + yaml_number(v[i], f.integer);
      value += "]";
    }
    const std::string line =
        fmt::format("{:{}}{}: {}", "", 2 * (path.size() - 1), path.back(), value);
    out += fmt::format("{:<40} # [{}] {}\n", line, f.unit, f.doc);
  }
  return out;
}

}  // namespace mmprint
