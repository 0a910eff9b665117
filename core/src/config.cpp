#include "mmprint/core/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include "mmprint/core/error.hpp"

namespace mmprint {

Config default_config() { return Config{}; }

namespace {

// The sections, each its library's table of keys, in the order `config show` writes them;
// a section below another's (control.ik in control) goes inside it.
template <class S>
void add_section(std::vector<ConfigEntry>& out, const std::string& prefix, S& (*of)(Config&),
                 const std::vector<ConfigKey<S>>& keys) {
  for (const ConfigKey<S>& k : keys) {
    ConfigEntry e;
    e.key = prefix + "." + k.name;
    e.count = k.count;
    e.whole = k.whole || k.integer;
    e.unit = k.unit;
    e.min = k.min;
    e.max = k.max;
    e.min_open = k.min_open;
    e.source = k.source;
    if (k.number) e.number = [of, f = k.number](Config& c) { return f(of(c)); };
    if (k.integer) e.integer = [of, f = k.integer](Config& c) { return f(of(c)); };
    if (k.text) e.text = [of, f = k.text](Config& c) { return f(of(c)); };
    if (k.rows) e.rows = [of, f = k.rows](Config& c) { return f(of(c)); };
    if (k.records) e.records = [of, f = k.records](Config& c) { return f(of(c)); };
    e.kinds = k.kinds;
    e.max_rows = k.max_rows;
    out.push_back(std::move(e));
  }
}

std::vector<ConfigEntry> make_entries() {
  std::vector<ConfigEntry> e;
  add_section(
      e, "geometry", +[](Config& c) -> Geometry& { return c.geometry; },
      kinematics::geometry_keys());
  add_section(
      e, "platform", +[](Config& c) -> PlatformConfig& { return c.platform; },
      drivers::platform_keys());
  add_section(
      e, "limits", +[](Config& c) -> JointLimits& { return c.limits; }, kinematics::limits_keys());
  add_section(
      e, "drive", +[](Config& c) -> DriveConfig& { return c.drive; }, drivers::drive_keys());
  add_section(
      e, "motor", +[](Config& c) -> MotorConfig& { return c.motor; }, drivers::motor_keys());
  add_section(
      e, "md25", +[](Config& c) -> Md25Config& { return c.md25; }, drivers::md25_keys());
  add_section(
      e, "dynamics", +[](Config& c) -> ArmDynamics& { return c.dynamics; },
      kinematics::dynamics_keys());
  add_section(
      e, "control", +[](Config& c) -> ControlConfig& { return c.control; },
      control::control_keys());
  add_section(
      e, "control.ik", +[](Config& c) -> IkConfig& { return c.control.ik; }, kinematics::ik_keys());
  add_section(
      e, "part", +[](Config& c) -> PartPlacement& { return c.part; }, gcode::part_keys());
  add_section(
      e, "gcode", +[](Config& c) -> GcodeConfig& { return c.gcode; }, gcode::gcode_keys());
  add_section(
      e, "print_head", +[](Config& c) -> PrintHeadConfig& { return c.print_head; },
      drivers::print_head_keys());
  add_section(
      e, "motion", +[](Config& c) -> MotionLimits& { return c.motion; }, planner::motion_keys());
  add_section(
      e, "print", +[](Config& c) -> PrintConfig& { return c.print; }, runtime::print_keys());
  add_section(
      e, "sim", +[](Config& c) -> SimConfig& { return c.sim; }, sim::sim_keys());
  add_section(
      e, "vision", +[](Config& c) -> VisionConfig& { return c.vision; }, vision::vision_keys());
  add_section(
      e, "vision.cameras.left", +[](Config& c) -> CameraConfig& { return c.vision.left; },
      vision::camera_keys());
  add_section(
      e, "vision.cameras.right", +[](Config& c) -> CameraConfig& { return c.vision.right; },
      vision::camera_keys());
  return e;
}

}  // namespace

const std::vector<ConfigEntry>& config_entries() {
  static const std::vector<ConfigEntry> entries = make_entries();
  return entries;
}

namespace {

SourceLocation mark_of(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, static_cast<std::uint64_t>(m.line + 1), static_cast<std::uint32_t>(m.column + 1)};
}

// A value as a message quotes it (between single quotes unless `quote` is false): its first
// line, at most 60 characters — a whole 10-MB value would bury the message.
std::string quoted(const std::string& s, bool quote = true) {
  constexpr std::size_t kMost = 60;
  const char* q = quote ? "'" : "";
  std::size_t n = std::min({s.size(), s.find_first_of("\r\n"), kMost});
  if (n == s.size()) return fmt::format("{}{}{}", q, s, q);
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;  // not mid-character
  return fmt::format("{}{}…{} ({} characters)", q, s.substr(0, n), q, s.size());
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return quoted(n.Scalar());
  if (n.IsSequence()) return fmt::format("a list of {}", n.size());
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// `key`: the name in messages (default: the field's own).
double read_number(const YAML::Node& n, const ConfigEntry& f, const std::string& file,
                   const std::string& key = {}) {
  const std::string& name = key.empty() ? f.key : key;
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
        mark_of(n, file), name,
        fmt::format("expected {}, got {}", f.whole ? "an integer" : "a number", describe(n)));
  }
  if (!std::isfinite(v))
    throw ConfigError(mark_of(n, file), name, fmt::format("must be finite, got {}", describe(n)));
  if (f.whole && v != std::floor(v))
    throw ConfigError(mark_of(n, file), name,
                      fmt::format("expected an integer, got {}", describe(n)));
  const bool below = f.min_open ? v <= f.min : v < f.min;
  if (below || v > f.max) {
    throw ConfigError(
        mark_of(n, file), name,
        fmt::format("{} [{}] is out of range: must be {} {} and <= {}", quoted(n.Scalar(), false),
                    f.unit, f.min_open ? ">" : ">=", f.min, f.max));
  }
  return v;
}

// A list of mappings, each `kind: NAME` and the fields its kind takes (sim.faults).
void read_records(const YAML::Node& n, const ConfigEntry& f, const std::string& file,
                  std::vector<ConfigRecord>& out) {
  const std::vector<RecordKind>& kinds = *f.kinds;
  std::string names;
  for (const RecordKind& k : kinds) names += (names.empty() ? "" : ", ") + std::string(k.kind);
  if (!n.IsSequence())
    throw ConfigError(mark_of(n, file), f.key,
                      fmt::format("expected a list of mappings ({{kind: …, …}}, the kinds: {}), "
                                  "got {}",
                                  names, describe(n)));
  if (static_cast<int>(n.size()) > f.max_rows)
    throw ConfigError(mark_of(n, file), f.key,
                      fmt::format("has {} entries: at most {} are allowed", n.size(), f.max_rows));
  out.clear();
  for (std::size_t r = 0; r < n.size(); ++r) {
    const YAML::Node row = n[r];
    const std::string at = fmt::format("{}[{}]", f.key, r);
    if (!row.IsMap())
      throw ConfigError(mark_of(row, file), at,
                        fmt::format("expected a mapping {{kind: …, …}}, got {}", describe(row)));
    const YAML::Node kind = static_cast<const YAML::Node&>(row)["kind"];
    if (!kind.IsDefined() || !kind.IsScalar())
      throw ConfigError(mark_of(row, file), at, fmt::format("has no kind (one of: {})", names));
    const auto k = std::find_if(kinds.begin(), kinds.end(),
                                [&](const RecordKind& x) { return kind.Scalar() == x.kind; });
    if (k == kinds.end())
      throw ConfigError(mark_of(kind, file), at + ".kind",
                        fmt::format("{} is not a kind (one of: {})", quoted(kind.Scalar()), names));
    ConfigRecord rec;
    rec.kind = k->kind;
    std::string fields;
    for (const RecordField& x : k->fields)
      fields += (fields.empty() ? "" : ", ") + std::string(x.name);
    std::set<std::string> given;
    for (auto it = row.begin(); it != row.end(); ++it) {
      const std::string field = it->first.IsScalar() ? it->first.Scalar() : std::string();
      if (field == "kind") continue;
      const std::string where = at + "." + field;
      if (!given.insert(field).second)
        throw ConfigError(mark_of(it->first, file), where, "is given twice: keep one");
      const auto x = std::find_if(k->fields.begin(), k->fields.end(),
                                  [&](const RecordField& y) { return field == y.name; });
      if (x == k->fields.end())
        throw ConfigError(mark_of(it->first, file), where,
                          fmt::format("is not a field of a {} (its fields: {})", k->kind, fields));
      if (!x->choices.empty()) {
        const YAML::Node v = it->second;  // a copy: the iterator's pair is a temporary
        if (!v.IsScalar() ||
            std::find(x->choices.begin(), x->choices.end(), v.Scalar()) == x->choices.end())
          throw ConfigError(
              mark_of(v, file), where,
              fmt::format("expected one of {}, got {}", fmt::join(x->choices, ", "), describe(v)));
        rec.names[field] = v.Scalar();
        continue;
      }
      ConfigEntry e;
      e.key = where;
      e.unit = x->unit;
      e.min = x->min;
      e.max = x->max;
      rec.numbers[field] = read_number(it->second, e, file);
    }
    for (const RecordField& x : k->fields) {
      if (given.count(x.name)) continue;
      if (x.required)
        throw ConfigError(
            mark_of(row, file), at,
            fmt::format("a {} needs its {} (its fields: {})", k->kind, x.name, fields));
      if (x.choices.empty())
        rec.numbers[x.name] = x.fallback;
      else
        rec.names[x.name] = x.choices.front();
    }
    out.push_back(std::move(rec));
  }
}

// A record as a YAML flow mapping, its fields in its kind's order.
std::string yaml_record(const ConfigRecord& r, const std::vector<RecordKind>& kinds);

// Recursively checks a mapping against the schema prefixes; reports the first unknown key.
// A key given twice in one mapping is refused with both its places: YAML readers keep one of
// the two (yaml-cpp the first), and an edit in the other would be lost without a word.
void check_keys(const YAML::Node& map, const std::string& prefix, const std::string& file,
                const std::set<std::string>& leaves, const std::set<std::string>& sections) {
  std::map<std::string, YAML::Mark> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(mark_of(it->first, file), prefix.empty() ? "(top level)" : prefix,
                        fmt::format("keys must be plain names, got {}", describe(it->first)));
    const std::string name = it->first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (const auto [first, fresh] = seen.emplace(name, it->first.Mark()); !fresh)
      throw ConfigError(mark_of(it->first, file), key,
                        fmt::format("is given twice, at line {} and at line {}: keep one",
                                    first->second.line + 1, it->first.Mark().line + 1));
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
  for (const ConfigEntry& f : config_entries()) {
    leaves.insert(f.key);
    std::string k = f.key;
    for (std::size_t dot = k.rfind('.'); dot != std::string::npos; dot = k.rfind('.')) {
      k.resize(dot);
      sections.insert(k);
    }
  }
  check_keys(root, "", name, leaves, sections);

  for (const ConfigEntry& f : config_entries()) {
    const YAML::Node n = find(root, f.key);
    if (!n.IsDefined()) continue;
    if (n.IsNull())
      throw ConfigError(mark_of(n, name), f.key,
                        "has no value (leave the key out to keep the default)");
    if (f.integer) {
      *f.integer(cfg) = static_cast<int>(read_number(n, f, name));
      continue;
    }
    if (f.text) {
      if (!n.IsScalar())
        throw ConfigError(mark_of(n, name), f.key,
                          fmt::format("expected a text, got {}", describe(n)));
      if (n.Scalar().size() > static_cast<std::size_t>(f.max))
        throw ConfigError(mark_of(n, name), f.key,
                          fmt::format("is longer than {} characters", f.max));
      *f.text(cfg) = n.Scalar();
      continue;
    }
    if (f.records) {
      read_records(n, f, name, *f.records(cfg));
      continue;
    }
    if (f.rows) {
      if (!n.IsSequence())
        throw ConfigError(mark_of(n, name), f.key,
                          fmt::format("expected a list of [{}] rows, got {}", f.unit, describe(n)));
      if (static_cast<int>(n.size()) > f.max_rows)
        throw ConfigError(mark_of(n, name), f.key,
                          fmt::format("has {} rows: at most {} are allowed", n.size(), f.max_rows));
      auto& rows = *f.rows(cfg);
      rows.assign(n.size(), {});
      for (std::size_t r = 0; r < n.size(); ++r) {
        const YAML::Node row = n[r];
        if (!row.IsSequence() || static_cast<int>(row.size()) != f.count)
          throw ConfigError(mark_of(row, name), fmt::format("{}[{}]", f.key, r),
                            fmt::format("expected a list of {} numbers [{}], got {}", f.count,
                                        f.unit, describe(row)));
        for (int i = 0; i < f.count; ++i)
          rows[r][static_cast<std::size_t>(i)] =
              read_number(row[i], f, name, fmt::format("{}[{}]", f.key, r));
      }
      continue;
    }
    double* dst = f.number(cfg);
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
  const std::string name = file.string();
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st))
    throw ConfigError(
        {name, 0, 0}, "(file)",
        fmt::format("cannot open the file: {}", ec ? ec.message() : std::string("no such file")));
  if (!std::filesystem::is_regular_file(st))
    throw ConfigError({name, 0, 0}, "(file)",
                      std::filesystem::is_directory(st)
                          ? "is a directory, not a configuration file"
                          : "is not a regular file (a device, a FIFO, a socket): a configuration "
                            "is read from a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError({name, 0, 0}, "(file)", "cannot open the file");
  // Read with a bound, not trusting the size stat gave (a file may grow as it is read).
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxConfigBytes)
      throw ConfigError(
          {name, 0, 0}, "(file)",
          fmt::format("is larger than {} MiB: not a configuration file", kMaxConfigBytes >> 20));
  }
  if (in.bad()) throw ConfigError({name, 0, 0}, "(file)", "cannot read the file");
  return parse_config(text, name);
}

void validate(const Config& c) {
  const auto fail = [](const char* key, std::string msg) {
    throw ConfigError({}, key, std::move(msg));
  };
  // Strokes: [min, max] with min < max.
  const auto stroke = [&](const char* key, const double(&r)[2], const char* unit) {
    if (!(r[0] < r[1]))
      fail(key,
           fmt::format("[{}, {}] {}: the minimum must be below the maximum", r[0], r[1], unit));
  };
  stroke("limits.rot_q", c.limits.rot_q, "rad");
  stroke("limits.z_q", c.limits.z_q, "m");
  stroke("limits.r_q", c.limits.r_q, "m");
  const auto inside = [&](const char* key, double v, const double(&r)[2], const char* range) {
    if (v < r[0] || v > r[1])
      fail(key, fmt::format("{} is outside {} [{}, {}]", v, range, r[0], r[1]));
  };
  inside("control.ik.rot_preferred", c.control.ik.rot_preferred, c.limits.rot_q, "limits.rot_q");
  inside("control.ik.r_preferred", c.control.ik.r_preferred, c.limits.r_q, "limits.r_q");
  inside("platform.initial_arm[0]", c.platform.initial_arm[0], c.limits.rot_q, "limits.rot_q");
  inside("platform.initial_arm[1]", c.platform.initial_arm[1], c.limits.z_q, "limits.z_q");
  inside("platform.initial_arm[2]", c.platform.initial_arm[2], c.limits.r_q, "limits.r_q");
  // The simulated EMG30's torque constant is (V - R*i0)/w0 with R = V/stall current: a
  // no-load current at or above the stall current leaves it none, or a negative one.
  if (!(c.sim.motor.no_load_current < c.motor.stall_current))
    fail("sim.motor.no_load_current",
         fmt::format("{} A is not below motor.stall_current ({} A): the motor would give no torque",
                     c.sim.motor.no_load_current, c.motor.stall_current));
  if (c.control.ik.yaw_task != 0)
    fail("control.ik.yaw_task",
         "1 (the nozzle's yaw a task too) does not track a print yet: the nozzle strays from "
         "the plan (tests/config_extremes.py); use 0");
  if (c.motor.rated_speed > c.motor.no_load_speed)
    fail("motor.rated_speed", "exceeds motor.no_load_speed: a motor is fastest without load");
  // No joint may be asked to go faster than its motor turns at its rated speed.
  const double w = c.motor.rated_speed;  // [rad/s] at the output shaft
  constexpr double kTwoPi = 2 * std::numbers::pi;
  const auto reachable = [&](const char* key, double limit, double max, const char* unit,
                             const char* how) {
    if (limit > max * (1 + 1e-9))
      fail(key, fmt::format("{} {} is more than the motor gives at its rated speed ({:.4g} {}, {})",
                            limit, unit, max, unit, how));
  };
  reachable("limits.velocity.v", c.limits.velocity.v, w * c.platform.wheel_radius, "m/s",
            "motor.rated_speed × platform.wheel_radius");
  reachable("limits.velocity.omega", c.limits.velocity.omega,
            2 * w * c.platform.wheel_radius / c.platform.track_width, "rad/s",
            "both wheels at rated speed, in opposite directions");
  reachable("limits.velocity.rot_dot", c.limits.velocity.rot_dot, w / c.drive.worm_ratio, "rad/s",
            "motor.rated_speed / drive.worm_ratio");
  reachable("limits.velocity.z_dot", c.limits.velocity.z_dot, w / kTwoPi * c.drive.lead_z, "m/s",
            "motor.rated_speed × drive.lead_z per turn");
  reachable("limits.velocity.r_dot", c.limits.velocity.r_dot, w / kTwoPi * c.drive.lead_r, "m/s",
            "motor.rated_speed × drive.lead_r per turn");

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
  if (c.print.tolerance_rms > c.print.tolerance_max)
    fail("print.tolerance.rms", fmt::format("{} m exceeds print.tolerance.max ({} m): an RMS "
                                            "is never above the largest value",
                                            c.print.tolerance_rms, c.print.tolerance_max));
  if (c.gcode.default_feed > m.max_velocity_xy)
    fail("gcode.default_feed", fmt::format("{} m/s exceeds motion.max_velocity.xy ({} m/s)",
                                           c.gcode.default_feed, m.max_velocity_xy));
  if (c.gcode.retraction.speed > m.max_velocity_e)
    fail("gcode.retraction.speed", "exceeds motion.max_velocity.e");
  if (c.gcode.retraction.unretract_speed > m.max_velocity_e)
    fail("gcode.retraction.unretract_speed", "exceeds motion.max_velocity.e");
  if (c.print_head.extruder_steps * m.max_velocity_e > 20000)
    fail("print_head.extruder_steps",
         fmt::format("{} steps/m at motion.max_velocity.e = {} m/s asks for {:.0f} steps/s; the "
                     "bridge makes at most 20 000 a second (lower one of the two)",
                     c.print_head.extruder_steps, m.max_velocity_e,
                     c.print_head.extruder_steps * m.max_velocity_e));
  if (c.gcode.retraction.length + c.gcode.retraction.unretract_extra < 0)
    fail("gcode.retraction.unretract_extra", "would pull back more filament than G10 retracts");
  for (const CameraConfig* cam : {&c.vision.left, &c.vision.right}) {
    const bool left = cam == &c.vision.left;
    const double* k = cam->intrinsics;
    if (!(k[0] > 0 && k[1] > 0))
      fail(left ? "vision.cameras.left.intrinsics" : "vision.cameras.right.intrinsics",
           fmt::format("fx = {}, fy = {} px: the focal lengths must be positive", k[0], k[1]));
    if (k[2] < 0 || k[2] > cam->resolution[0] || k[3] < 0 || k[3] > cam->resolution[1])
      fail(left ? "vision.cameras.left.intrinsics" : "vision.cameras.right.intrinsics",
           fmt::format("the principal point ({}, {}) px is outside the {} x {} image", k[2], k[3],
                       cam->resolution[0], cam->resolution[1]));
  }
  const double dx = c.vision.right.position[0] - c.vision.left.position[0],
               dy = c.vision.right.position[1] - c.vision.left.position[1],
               dz = c.vision.right.position[2] - c.vision.left.position[2];
  if (std::sqrt(dx * dx + dy * dy + dz * dz) < 1e-3)
    fail("vision.cameras.right.position",
         "is within 1 mm of the left camera's: a stereo pair needs a baseline");
  if (c.vision.enabled && c.vision.targets.empty())
    fail("vision.targets",
         "is empty while vision.enabled is 1: give the map of the targets, or set "
         "vision.enabled: 0 (odometry alone)");
  // The simulator's cameras give the host frames of the size it is calibrated for (sim/camera
  // refuses others): said here, so that `config check` says it too.
  const double* sim_res = c.sim.camera.resolution;
  if (sim_res[0] != 0 || sim_res[1] != 0)
    for (const CameraConfig* cam : {&c.vision.left, &c.vision.right})
      if (sim_res[0] != cam->resolution[0] || sim_res[1] != cam->resolution[1])
        fail("sim.camera.resolution",
             fmt::format("{} x {}: the frames must be of the size the cameras are calibrated for "
                         "({} x {}, vision.cameras.*.resolution), or 0 0 for that size",
                         sim_res[0], sim_res[1], cam->resolution[0], cam->resolution[1]));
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

std::string yaml_record(const ConfigRecord& r, const std::vector<RecordKind>& kinds) {
  std::string out = "{kind: " + r.kind;
  for (const RecordKind& k : kinds) {
    if (r.kind != k.kind) continue;
    for (const RecordField& x : k.fields) {
      out += fmt::format(", {}: ", x.name);
      out += x.choices.empty() ? yaml_number(r.number(x.name), false) : r.name(x.name);
    }
  }
  return out + "}";
}

}  // namespace

namespace {
// A dotted key's sections and leaf: "vision.cameras.left.roll" → vision, cameras, left, roll.
std::vector<std::string> key_path(const std::string& key) {
  std::vector<std::string> path;
  for (std::size_t pos = 0;;) {
    const std::size_t dot = key.find('.', pos);
    path.push_back(key.substr(pos, dot == std::string::npos ? key.npos : dot - pos));
    if (dot == std::string::npos) return path;
    pos = dot + 1;
  }
}
}  // namespace

namespace {

// A key's value as YAML text (rows: each on its own line, `indent` deeper).
std::string yaml_value(const ConfigEntry& f, Config& c, const std::string& indent) {
  if (f.records) {
    const auto& records = *f.records(c);
    if (records.empty()) return "[]";
    std::string out;
    for (const ConfigRecord& r : records) out += "\n" + indent + "  - " + yaml_record(r, *f.kinds);
    return out;
  }
  if (f.rows) {
    const auto& rows = *f.rows(c);
    if (rows.empty()) return "[]";
    std::string out;
    for (const auto& row : rows) {
      out += "\n" + indent + "  - [";
      for (std::size_t i = 0; i < row.size(); ++i)
        out += (i ? ", " : "") + yaml_number(row[i], false);
      out += "]";
    }
    return out;
  }
  if (f.text) {
    std::string value = "\"";
    for (const char ch : *f.text(c)) {
      if (ch == '"' || ch == '\\') value += '\\';
      value += ch;
    }
    return value + '"';
  }
  if (f.integer) return fmt::format("{}", *f.integer(c));
  const double* v = f.number(c);
  if (f.count == 1) return yaml_number(*v, f.whole);
  std::string value = "[";
  for (int i = 0; i < f.count; ++i) value += (i ? ", " : "") + yaml_number(v[i], f.whole);
  return value + "]";
}

// The keys as a tree of sections, each section's children in the order they first appear:
// every section is written once, whatever the order of the tables that fill it.
struct YamlSection {
  std::string name;
  const ConfigEntry* leaf = nullptr;
  std::vector<YamlSection> children;
  YamlSection& child(const std::string& n) {
    for (YamlSection& s : children)
      if (s.name == n && !s.leaf) return s;
    children.push_back({n, nullptr, {}});
    return children.back();
  }
};

void write_section(const YamlSection& s, Config& c, std::size_t depth, std::string& out) {
  const std::string indent(2 * depth, ' ');
  for (const YamlSection& k : s.children) {
    if (!k.leaf) {
      out += indent + k.name + ":\n";
      write_section(k, c, depth + 1, out);
      continue;
    }
    const std::string value = yaml_value(*k.leaf, c, indent);
    const bool block = value.starts_with('\n');  // the target map's rows
    const std::string line = indent + k.name + ":" + (block ? "" : " " + value);
    out += fmt::format("{:<40} # [{}] {}\n", line, k.leaf->unit, k.leaf->source);
    if (block) out += value.substr(1) + "\n";
  }
}

}  // namespace

std::string to_yaml(const Config& config) {
  Config c = config;
  YamlSection root;
  for (const ConfigEntry& f : config_entries()) {
    const std::vector<std::string> path = key_path(f.key);
    YamlSection* s = &root;
    for (std::size_t d = 0; d + 1 < path.size(); ++d) s = &s->child(path[d]);
    s->children.push_back({path.back(), &f, {}});
  }
  std::string out =
      "# mmprint effective configuration (SI units: m, s, rad, degC).\n"
      "# Every key may be given in a --config file; absent keys keep these values.\n";
  write_section(root, c, 0, out);
  return out;
}

std::string key_table(const Config& config, bool tsv) {
  Config c = config;
  std::string out;
  if (tsv) out = "key\tkind\tcount\tunit\tmin\tmin_open\tmax\tvalue\n";
  for (const ConfigEntry& f : config_entries()) {
    const char* kind = f.records   ? "records"
                       : f.rows    ? "rows"
                       : f.text    ? "text"
                       : f.integer ? "integer"
                                   : "number";
    std::string value;
    if (f.records) {
      value = fmt::format("{}", f.records(c)->size());
    } else if (f.rows) {
      value = fmt::format("{}", f.rows(c)->size());
    } else if (f.text) {
      value = *f.text(c);
      std::replace_if(
          value.begin(), value.end(), [](char ch) { return ch == '\t' || ch == '\n'; }, ' ');
    } else if (f.integer) {
      value = fmt::format("{}", *f.integer(c));
    } else {
      for (int i = 0; i < f.count; ++i)
        value += (i ? " " : "") + yaml_number(f.number(c)[i], f.whole);
    }
    if (tsv) {
      out += fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n", f.key, kind, f.count, f.unit, f.min,
                         f.min_open ? 1 : 0, f.rows || f.records ? f.max_rows : f.max, value);
      continue;
    }
    std::string range = fmt::format("{}{}, {}]", f.min_open ? "(" : "[", f.min, f.max);
    if (f.records) {
      range = fmt::format("at most {} mappings", f.max_rows);
      value += " mappings";
    } else if (f.rows) {
      range = fmt::format("at most {} rows of {}", f.max_rows, f.count);
      value += " rows";
    } else if (f.text) {
      range = fmt::format("at most {} characters", f.max);
      value = "\"" + value + "\"";
    }
    out +=
        fmt::format("{:<40} {:<8} {:<24} {}\n{:<4}{}\n", f.key, f.unit, range, value, "", f.source);
  }
  return out;
}

namespace {
// Down the sections (made where absent) to the leaf; a Node is a handle into its tree.
void set_path(YAML::Node node, const std::vector<std::string>& path, std::size_t d,
              const YAML::Node& value) {
  if (d + 1 == path.size()) {
    node[path[d]] = value;
    return;
  }
  if (!node[path[d]].IsMap()) node[path[d]] = YAML::Node(YAML::NodeType::Map);
  set_path(node[path[d]], path, d + 1, value);
}
}  // namespace

std::string set_config_keys(std::string_view yaml_text, const std::string& name,
                            const Config& values, const std::vector<std::string>& keys) {
  parse_config(yaml_text, name);  // a configuration to begin with
  YAML::Node root = YAML::Load(std::string(yaml_text));
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  Config c = values;
  for (const std::string& key : keys) {
    const auto f = std::find_if(config_entries().begin(), config_entries().end(),
                                [&key](const ConfigEntry& x) { return key == x.key; });
    if (f == config_entries().end())
      throw ConfigError({name, 0, 0}, key, "not a configuration key");
    YAML::Node value;
    if (f->text) {
      value = *f->text(c);
    } else if (f->integer) {
      value = fmt::format("{}", *f->integer(c));
    } else if (f->records) {
      value = YAML::Node(YAML::NodeType::Sequence);
      for (const ConfigRecord& r : *f->records(c))
        value.push_back(YAML::Load(yaml_record(r, *f->kinds)));
    } else if (f->rows) {
      for (const auto& row : *f->rows(c)) {
        YAML::Node r(YAML::NodeType::Sequence);
        for (const double x : row) r.push_back(yaml_number(x, false));
        r.SetStyle(YAML::EmitterStyle::Flow);
        value.push_back(r);
      }
    } else if (const double* v = f->number(c); f->count == 1) {
      value = yaml_number(*v, f->whole);
    } else {
      for (int i = 0; i < f->count; ++i) value.push_back(yaml_number(v[i], f->whole));
      value.SetStyle(YAML::EmitterStyle::Flow);
    }
    set_path(root, key_path(key), 0, value);
  }
  YAML::Emitter out;
  out.SetIndent(2);
  out << root;
  std::string text = std::string(out.c_str()) + "\n";
  parse_config(text, name);  // what was written reads back
  return text;
}

}  // namespace mmprint
