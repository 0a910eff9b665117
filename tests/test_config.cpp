#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "testing.hpp"

using namespace mmprint;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    parse_config(yaml, "robot.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, DefaultsRoundTripThroughYaml) {
  const Config d = default_config();
  const Config back = parse_config(to_yaml(d), "shown.yaml");
  EXPECT_EQ(to_yaml(back), to_yaml(d));
  EXPECT_EQ(back.gcode.arc_tolerance, d.gcode.arc_tolerance);
  EXPECT_EQ(back.motion.junction_deviation, d.motion.junction_deviation);
  EXPECT_EQ(back.gcode.extruders, d.gcode.extruders);
}

TEST(Config, ValuesOverTheDefaults) {
  const Config c = parse_config(
      "part:\n  origin: [1.5, -2, 0.25]\n  yaw: 0.5\ngcode:\n  arc_tolerance: 2.0e-5\n"
      "  extruders: 2\n",
      "robot.yaml");
  EXPECT_EQ(c.part.origin.x(), 1.5);
  EXPECT_EQ(c.part.origin.y(), -2.0);
  EXPECT_EQ(c.part.yaw, 0.5);
  EXPECT_EQ(c.gcode.arc_tolerance, 2e-5);
  EXPECT_EQ(c.gcode.extruders, 2);
  EXPECT_EQ(c.gcode.default_feed, default_config().gcode.default_feed);
  // Non-default values survive config show too.
  EXPECT_EQ(to_yaml(parse_config(to_yaml(c), "x")), to_yaml(c));
  EXPECT_EQ(error_of(""), "");
}

TEST(Config, UnknownKeysNameThePlace) {
  EXPECT_EQ(error_of("gcode:\n  arc_tolerence: 1e-5\n"),
            "robot.yaml:2:3: error: gcode.arc_tolerence: unknown key (known here: retraction, "
            "arc_tolerance, default_feed, extruders, max_bed_temperature, max_coordinate, "
            "max_hotend_temperature, max_job_duration)");
  EXPECT_NE(error_of("gcodes: {}\n").find("robot.yaml:1:1: error: gcodes: unknown key"),
            std::string::npos);
}

TEST(Config, WrongTypesAndRanges) {
  EXPECT_EQ(error_of("part:\n  yaw: fast\n"),
            "robot.yaml:2:8: error: part.yaw: expected a number, got 'fast'");
  EXPECT_EQ(error_of("part:\n  origin: [1, 2]\n"),
            "robot.yaml:2:11: error: part.origin: expected a list of 3 numbers, got a list of 2");
  EXPECT_NE(
      error_of("gcode:\n  arc_tolerance: 0\n").find("gcode.arc_tolerance: 0 [m] is out of range"),
      std::string::npos);
  EXPECT_NE(error_of("gcode:\n  arc_tolerance: -1\n").find("out of range"), std::string::npos);
  EXPECT_NE(error_of("gcode:\n  arc_tolerance: .nan\n").find("must be finite"), std::string::npos);
  EXPECT_NE(error_of("gcode:\n  extruders: 1.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of("gcode:\n  extruders: true\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of("gcode: 5\n").find("gcode: expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]\n").find("expected a mapping of sections"), std::string::npos);
  EXPECT_NE(error_of("part: {yaw: [1\n").find("robot.yaml:"), std::string::npos);  // syntax
}

TEST(Config, InconsistentValues) {
  EXPECT_NE(error_of("motion:\n  acceleration:\n    print: 5\n")
                .find("motion.acceleration.print: 5 m/s^2 exceeds motion.max_acceleration.xy"),
            std::string::npos);
  EXPECT_NE(error_of("gcode:\n  default_feed: 1.0\n").find("gcode.default_feed"),
            std::string::npos);
  // The extruder's top speed in steps: beyond the bridge's 20 000 a second.
  EXPECT_NE(error_of("print_head:\n  extruder_steps: 400000\n")
                .find("print_head.extruder_steps: 400000 steps/m at motion.max_velocity.e = "
                      "0.12 m/s asks for 48000 steps/s"),
            std::string::npos);
  EXPECT_EQ(
      parse_config("print_head:\n  extruder_steps: 160000\n", "p.yaml").print_head.extruder_steps,
      160000.0);
}

TEST(Config, RobotKeys) {
  const Config c = parse_config(
      "geometry: {hplat: 0.2, dbase: 0.05, alpha: 0.1, ee: 0.19}\n"
      "platform: {wheel_radius: 0.04, track_width: 0.3, initial_pose: [1, 2, 0.5]}\n"
      "limits:\n  rot_q: [-1, 1]\n  velocity: {v: 0.2}\ncontrol: {rate_hz: 200}\n",
      "robot.yaml");
  EXPECT_EQ(c.geometry.hplat, 0.2);
  EXPECT_EQ(c.geometry.alpha, 0.1);
  EXPECT_EQ(c.platform.initial_pose.z(), 0.5);
  EXPECT_EQ(c.limits.rot_q[0], -1.0);
  EXPECT_EQ(c.limits.velocity.v, 0.2);
  EXPECT_EQ(c.limits.velocity.omega, default_config().limits.velocity.omega);
  EXPECT_EQ(c.control.rate_hz, 200.0);
  // Every key the contract names is printed by config show.
  const std::string shown = to_yaml(default_config());
  for (const char* key : {"hplat:", "dbase:", "alpha:", "ee:", "wheel_radius:", "track_width:",
                          "initial_pose:", "rot_q:", "z_q:", "r_q:", "velocity:", "acceleration:",
                          "omega:", "rot_dot:", "z_dot:", "r_dot:", "origin:", "yaw:", "rate_hz:"})
    EXPECT_NE(shown.find(key), std::string::npos) << key;
}

TEST(Config, RobotValuesAreChecked) {
  EXPECT_EQ(error_of("limits:\n  z_q: [0.2, 0.1]\n"),
            "robot.yaml: error: limits.z_q: [0.2, 0.1] m: the minimum must be below the maximum");
  EXPECT_EQ(error_of("platform:\n  wheel_radius: 0\n"),
            "robot.yaml:2:17: error: platform.wheel_radius: 0 [m] is out of range: must be >= "
            "0.005 and <= 1");
  EXPECT_EQ(error_of("control:\n  platform:\n    k1: 0\n"),
            "robot.yaml:3:9: error: control.platform.k1: 0 [1/s] is out of range: must be > 0 "
            "and <= 15");
  EXPECT_NE(error_of("limits:\n  velocity:\n    r_dot: 0.05\n")
                .find("limits.velocity.r_dot: 0.05 m/s is more than the motor gives at its rated "
                      "speed (0.02267 m/s"),
            std::string::npos);
  EXPECT_NE(error_of("drive:\n  worm_ratio: 60\n").find("limits.velocity.rot_dot"),
            std::string::npos);  // a slower worm gear makes the default limit unreachable
  EXPECT_NE(error_of("geometry:\n  hplat:\n").find("geometry.hplat: has no value"),
            std::string::npos);
  EXPECT_NE(error_of("motor: {rated_speed: 30}\n").find("motor.rated_speed"), std::string::npos);
  EXPECT_EQ(error_of("control:\n  ik:\n    r_preferred: 0.4\n"),
            "robot.yaml: error: control.ik.r_preferred: 0.4 is outside limits.r_q [0.05, 0.3]");
  EXPECT_NE(error_of("control:\n  ik:\n    yaw_task: 2\n").find("control.ik.yaw_task"),
            std::string::npos);
  EXPECT_NE(error_of("control:\n  ik:\n    kp_period: 1.5\n").find("out of range"),
            std::string::npos);
}

TEST(Config, MissingFile) {
  try {
    load_config("/nonexistent/robot.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// A configuration is a regular file of bounded size: a directory is not "the defaults", and
// /dev/zero or a FIFO is refused before a byte is read (they would be read without end, or
// block); a file beyond the bound is refused without reading it all.
TEST(Config, OnlyARegularFileOfBoundedSizeIsRead) {
  namespace fs = std::filesystem;
  const auto message = [](const fs::path& p) {
    try {
      load_config(p);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const fs::path dir = mmprint::testing::temp_path("config_files");
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_NE(message(dir).find("is a directory, not a configuration file"), std::string::npos)
      << message(dir);
  EXPECT_NE(message("/dev/zero").find("is not a regular file"), std::string::npos)
      << message("/dev/zero");
  const fs::path fifo = dir / "robot.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(message(fifo).find("is not a regular file"), std::string::npos);  // no block
  const fs::path big = dir / "big.yaml";
  {
    std::ofstream out(big);
    const std::string comment = "# " + std::string(1 << 20, 'x') + "\n";
    for (std::size_t i = 0; i <= kMaxConfigBytes >> 20; ++i) out << comment;
  }
  EXPECT_NE(message(big).find("is larger than 16 MiB"), std::string::npos) << message(big);
  fs::remove_all(dir);
}

// Values the runtime cannot live with are refused by the configuration itself (`config
// check` and --config alike): limits of 1e-300 (a job of 10^15 hours), an IK weight of 1e-300
// (39 m of tracking error, exit 0), cameras of 16 384 px (minutes and gigabytes a second of
// print), a simulated camera size that `print` would refuse.
TEST(Config, RefusesValuesTheRuntimeCannotLiveWith) {
  EXPECT_NE(error_of("limits:\n  velocity:\n    v: 1e-300\n")
                .find("limits.velocity.v: 1e-300 [m/s] is out of range: must be >= 0.001"),
            std::string::npos)
      << error_of("limits:\n  velocity:\n    v: 1e-300\n");
  EXPECT_NE(error_of("limits:\n  acceleration:\n    z_dot: 1e-300\n").find("must be >= 0.0001"),
            std::string::npos);
  EXPECT_NE(error_of("control:\n  ik:\n    weight_v: 1e-300\n")
                .find("control.ik.weight_v: 1e-300 [1] is out of range: must be >= 0.001"),
            std::string::npos)
      << error_of("control:\n  ik:\n    weight_v: 1e-300\n");
  EXPECT_NE(error_of("vision:\n  cameras:\n    left:\n      resolution: [16384, 480]\n")
                .find("is out of range: must be >= 16 and <= 4096"),
            std::string::npos)
      << error_of("vision:\n  cameras:\n    left:\n      resolution: [16384, 480]\n");
  EXPECT_NE(error_of("sim:\n  camera:\n    resolution: [320, 240]\n")
                .find("sim.camera.resolution: 320 x 240: the frames must be of the size the "
                      "cameras are calibrated for (640 x 480"),
            std::string::npos)
      << error_of("sim:\n  camera:\n    resolution: [320, 240]\n");
  EXPECT_EQ(error_of("sim:\n  camera:\n    resolution: [640, 480]\n"), "");
  EXPECT_EQ(error_of("limits:\n  velocity:\n    v: 0.001\n"), "");
}

// `config keys`: each key once, with its unit, range and value; --tsv for scripts
// (tests/config_extremes.py reads it), eight fields a line.
TEST(Config, KeyTableListsEveryKeyWithItsRange) {
  Config c = default_config();
  c.limits.velocity.v = 0.25;
  const std::string table = key_table(c, false);
  EXPECT_NE(
      table.find(
          "limits.velocity.v                        m/s      [0.001, 10]              0.25\n"),
      std::string::npos)
      << table.substr(0, 2000);
  EXPECT_NE(table.find("platform.track_width                     m        [0.02, 5]"),
            std::string::npos);
  EXPECT_NE(table.find("control.platform.k1                      1/s      (0, 15]"),
            std::string::npos);
  EXPECT_NE(
      table.find("vision.targets                           m, m, m, rad at most 100000 rows of 4"),
      std::string::npos);
  const std::string tsv = key_table(c, true);
  std::istringstream lines(tsv);
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), '\t'), 7) << line;
    ++n;
  }
  EXPECT_EQ(n, config_entries().size() + 1);  // and the header
  EXPECT_NE(tsv.find("\nlimits.velocity.v\tnumber\t1\tm/s\t0.001\t0\t10\t0.25\n"),
            std::string::npos);
  EXPECT_NE(
      tsv.find("\nplatform.initial_arm\tnumber\t3\trad, m, m\t-6.3\t0\t6.3\t0.0 0.005 0.175\n"),
      std::string::npos);
}

// Messages quote at most a line, 60 characters, of the value at fault.
TEST(Config, MessagesQuoteAtMostALineOfTheValue) {
  const std::string huge = std::string(10 << 20, '7');
  const std::string e = error_of("limits:\n  velocity:\n    v: 1" + huge + "\n");
  EXPECT_LT(e.size(), 400u) << e.size();
  EXPECT_NE(e.find("'1777"), std::string::npos) << e;
  EXPECT_NE(e.find("…' (10485761 characters)"), std::string::npos) << e;
  const std::string t = error_of("limits:\n  velocity:\n    v: \"a\\nb" + huge + "\"\n");
  EXPECT_LT(t.size(), 400u) << t.size();
  EXPECT_NE(t.find("'a…'"), std::string::npos) << t;
}

TEST(Config, CamerasAndTargetMap) {
  const Config c = parse_config(
      "vision:\n"
      "  cameras:\n"
      "    left: {source: \"http://127.0.0.1:8081/left.mjpg\", position: [-0.05, 0.1, 0.3]}\n"
      "    right: {source: \"1\", intrinsics: [600, 601, 320, 240]}\n"
      "  targets:\n"
      "    - [0, 1, 0.3, -1.57]\n"
      "    - [0.2, 1, 0.3, -1.57]\n",
      "robot.yaml");
  EXPECT_EQ(c.vision.left.source, "http://127.0.0.1:8081/left.mjpg");
  EXPECT_EQ(c.vision.right.source, "1");
  EXPECT_EQ(c.vision.left.position[2], 0.3);
  EXPECT_EQ(c.vision.right.intrinsics[1], 601.0);
  ASSERT_EQ(c.vision.targets.size(), 2u);
  EXPECT_EQ(c.vision.targets[1][0], 0.2);
  EXPECT_EQ(c.vision.targets[1][3], -1.57);
  // The text and the rows survive config show (a quote and a backslash in the text too).
  Config q = c;
  q.vision.left.source = "C:\\cams\\\"left\".avi";
  const Config back = parse_config(to_yaml(q), "shown.yaml");
  EXPECT_EQ(back.vision.left.source, q.vision.left.source);
  EXPECT_EQ(back.vision.targets, q.vision.targets);
  EXPECT_EQ(to_yaml(back), to_yaml(q));
  // The default map: a room, every 10 cm; the left wall (y = 0.6 m) first.
  const Config d = default_config();
  ASSERT_EQ(d.vision.targets.size(), 31u + 19u + 39u + 19u);
  EXPECT_EQ(d.vision.targets[30][0], 2.4);
}

TEST(Config, CamerasAndTargetMapAreChecked) {
  EXPECT_EQ(error_of("vision:\n  targets:\n    - [0, 1, 0.3]\n"),
            "robot.yaml:3:7: error: vision.targets[0]: expected a list of 4 numbers [m, m, m, "
            "rad], got a list of 3");
  EXPECT_EQ(error_of("vision:\n  targets: 5\n"),
            "robot.yaml:2:12: error: vision.targets: expected a list of [m, m, m, rad] rows, got "
            "'5'");
  EXPECT_NE(error_of("vision:\n  targets:\n    - [0, 1, x, 0]\n")
                .find("robot.yaml:3:14: error: vision.targets[0]: expected a number, got 'x'"),
            std::string::npos);
  EXPECT_EQ(error_of("vision:\n  cameras:\n    left: {source: [1]}\n"),
            "robot.yaml:3:20: error: vision.cameras.left.source: expected a text, got a list of 1");
  EXPECT_NE(error_of("vision:\n  targets: []\n")
                .find("vision.targets: is empty while vision.enabled is 1"),
            std::string::npos);
  EXPECT_EQ(error_of("vision:\n  enabled: 0\n  targets: []\n"), "");
  EXPECT_NE(error_of("vision:\n  cameras:\n    right: {position: [-0.06, 0.1, 0.2]}\n")
                .find("vision.cameras.right.position: is within 1 mm of the left camera's"),
            std::string::npos);
  EXPECT_NE(error_of("vision:\n  cameras:\n    left: {intrinsics: [500, 500, 700, 240]}\n")
                .find("the principal point (700, 240) px is outside the 640 x 480 image"),
            std::string::npos);
  EXPECT_NE(error_of("vision:\n  cameras:\n    left: {resolution: [640.5, 480]}\n")
                .find("expected an integer"),
            std::string::npos);
}

// `config show` writes each key once, in one mapping per section, and what it writes reads back
// as exactly the configuration it showed — for every key of every section, changed from its
// default one at a time (a value with all of a double's digits, another integer, a text that
// needs quoting, another target map).
TEST(Config, ShowReadsBackExactlyForEveryKey) {
  const std::vector<ConfigEntry>& entries = config_entries();
  ASSERT_GT(entries.size(), 150u);
  std::set<std::string> keys;
  for (const ConfigEntry& e : entries) EXPECT_TRUE(keys.insert(e.key).second) << e.key;
  int changed = 0;
  for (const ConfigEntry& e : entries) {
    bool shown = false;
    for (const double direction : {1.0, -1.0}) {
      Config c = default_config();
      if (e.number) {
        double* v = e.number(c);
        for (int i = 0; i < e.count; ++i) {
          const double step = e.whole ? 1.0 : (e.max - e.min) * 7.391e-7 + std::abs(v[i]) * 3.1e-9;
          v[i] = std::clamp(v[i] + direction * step, e.min, e.max);
        }
      } else if (e.integer) {
        *e.integer(c) = static_cast<int>(std::clamp(*e.integer(c) + direction, e.min, e.max));
      } else if (e.text) {
        *e.text(c) = "http://127.0.0.1:8090/a \"b\" c\\d ü";
      } else if (e.records) {  // one of each kind, its numbers far from round
        auto& records = *e.records(c);
        for (const RecordKind& k : *e.kinds) {
          ConfigRecord r;
          r.kind = k.kind;
          for (const RecordField& f : k.fields) {
            if (!f.choices.empty())
              r.names[f.name] = f.choices.back();
            else
              r.numbers[f.name] = f.min + (f.max - f.min) * (0.5 + direction * 0.123456789012345);
          }
          records.push_back(r);
        }
      } else {
        auto& rows = *e.rows(c);
        rows.resize(rows.size() / 2);
        for (auto& r : rows) r[0] += direction * 0.123456789012345;
      }
      try {
        validate(c);
      } catch (const ConfigError&) {
        continue;  // this change breaks a cross-key rule: the other direction
      }
      const std::string shown_text = to_yaml(c);
      const Config back = parse_config(shown_text, "shown.yaml");  // refuses a key given twice
      Config a = c, b = back;
      if (e.number) {
        for (int i = 0; i < e.count; ++i) EXPECT_EQ(e.number(a)[i], e.number(b)[i]) << e.key;
      } else if (e.integer) {
        EXPECT_EQ(*e.integer(a), *e.integer(b)) << e.key;
      } else if (e.text) {
        EXPECT_EQ(*e.text(a), *e.text(b)) << e.key;
      } else if (e.records) {
        EXPECT_EQ(*e.records(a), *e.records(b)) << e.key;
        EXPECT_EQ(e.records(b)->size(), e.kinds->size()) << e.key;
      } else {
        EXPECT_EQ(*e.rows(a), *e.rows(b)) << e.key;
      }
      EXPECT_EQ(to_yaml(back), shown_text) << e.key;  // every other key came back too
      shown = true;
      ++changed;
      break;
    }
    EXPECT_TRUE(shown) << e.key << ": no change of it passes validation";
  }
  EXPECT_EQ(changed, static_cast<int>(entries.size()));
}

// sim.faults: a list of mappings, each of a kind and the fields it takes; the fields not
// given hold their fallbacks; anything else is refused at its place, naming the kinds or the
// fields there are.
TEST(Config, FaultsAreReadWithTheirKindsAndFields) {
  const Config c = parse_config(
      "sim:\n  faults:\n    - {kind: slip, at: 60, for: 2, wheel: left, fraction: 0.5}\n"
      "    - {kind: camera_blackout, at: 100, for: 30}\n"
      "    - {kind: bump, at: 200, dx: 0.01, dy: 0.0, dtheta: 0.02}\n"
      "    - {kind: stall, at: 300, for: 5, motor: right_wheel}\n"
      "    - {kind: encoder_dead, at: 400, motor: z}\n",
      "robot.yaml");
  ASSERT_EQ(c.sim.faults.size(), 5u);
  EXPECT_EQ(c.sim.faults[0].kind, "slip");
  EXPECT_EQ(c.sim.faults[0].name("wheel"), "left");
  EXPECT_EQ(c.sim.faults[0].number("fraction"), 0.5);
  EXPECT_EQ(c.sim.faults[3].name("motor"), "right_wheel");
  EXPECT_EQ(c.sim.faults[4].number("for"), 0.0);  // not given: the rest of the run
  EXPECT_TRUE(default_config().sim.faults.empty());
  const auto error = [](const std::string& faults) {
    return error_of("sim:\n  faults:\n" + faults);
  };
  EXPECT_NE(error("    - {kind: quake, at: 3}\n")
                .find("robot.yaml:3:14: error: sim.faults[0].kind: 'quake' is not a kind (one "
                      "of: slip, stall, encoder_dead, camera_blackout, bump)"),
            std::string::npos);
  EXPECT_NE(error("    - {at: 3}\n").find("sim.faults[0]: has no kind"), std::string::npos);
  EXPECT_NE(error("    - {kind: slip, at: 3, for: 1, wheel: left}\n")
                .find("sim.faults[0]: a slip needs its fraction (its fields: at, for, wheel, "
                      "fraction)"),
            std::string::npos);
  EXPECT_NE(error("    - {kind: slip, at: 3, for: 1, wheel: middle, fraction: 0.5}\n")
                .find("sim.faults[0].wheel: expected one of left, right, got 'middle'"),
            std::string::npos);
  EXPECT_NE(error("    - {kind: bump, at: 3, dz: 1}\n")
                .find("sim.faults[0].dz: is not a field of a bump (its fields: at, dx, dy, "
                      "dtheta)"),
            std::string::npos);
  EXPECT_NE(error("    - {kind: bump, at: 3}\n    - {kind: bump, at: -1}\n")
                .find("sim.faults[1].at: -1 [s] is out of range"),
            std::string::npos);
  EXPECT_NE(error("    - {kind: bump, at: 3, dx: 0.1, dx: 0.2}\n").find("is given twice"),
            std::string::npos);
  EXPECT_NE(error("    - 4\n").find("sim.faults[0]: expected a mapping"), std::string::npos);
  EXPECT_NE(error("    3\n").find("sim.faults: expected a list of mappings"), std::string::npos);
}

// A key given twice — a whole section, or a key within one — is an error that names both
// lines, never a silent choice of one of the two.
TEST(Config, AKeyGivenTwiceNamesBothLines) {
  const std::string sections =
      error_of("control:\n  rate_hz: 100.0\nsim:\n  seed: 2\ncontrol:\n  ik:\n    leash: 0.1\n");
  EXPECT_NE(
      sections.find("robot.yaml:5:1: error: control: is given twice, at line 1 and at line 5"),
      std::string::npos)
      << sections;
  const std::string leaf = error_of("sim:\n  seed: 2\n  ideal: 1\n  seed: 3\n");
  EXPECT_NE(leaf.find("robot.yaml:4:3: error: sim.seed: is given twice, at line 2 and at line 4"),
            std::string::npos)
      << leaf;
}
