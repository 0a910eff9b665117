#include <gtest/gtest.h>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"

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
            "max_hotend_temperature)");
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
}

TEST(Config, MissingFile) {
  try {
    load_config("/nonexistent/robot.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}
