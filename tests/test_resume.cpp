// Going on with a stopped print: the resume state's file (written whole, read back exactly,
// anything else refused at its place) and the plan of a resumed job — the lines before the
// point read but not moved, the nozzle brought over it lifted, lowered, primed, and the rest of
// the line under way from the point on.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/line_reader.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/runtime/plan.hpp"
#include "mmprint/runtime/resume.hpp"
#include "testing.hpp"

using namespace mmprint;

namespace {

std::string error_of(const std::string& text, const std::string& gcode = "part.gcode") {
  const std::string path = mmprint::testing::temp_path("state.resume");
  std::ofstream(path) << text;
  try {
    runtime::read_resume(path, gcode);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Three lines of a square's side, extruding, after a travel to its corner (line 5).
const char* kPart =
    "G21\nG90\nM83\nM104 S200\nG1 X0 Y0 Z0.3 F3000\n"  // lines 1-5
    "G1 X10 Y0 E1 F900\n"                              // 6
    "G1 X10 Y10 E1\n"                                  // 7
    "G1 X0 Y10 E1\n";                                  // 8

struct Period {
  Eigen::Vector3d nozzle;
  double e;
  std::uint64_t line;
};

std::vector<Period> plan_of(const Config& c, const runtime::ResumePoint& from, double* origin) {
  gcode::Reader reader(memory_source(kPart), "part.gcode", c);
  runtime::GcodePlan plan(reader, c);
  plan.resume_from(from, c.print.pause_lift, c.print.pause_retract);
  std::vector<Period> out;
  runtime::PlanPoint p;
  while (plan.next(p)) out.push_back({p.nozzle, p.e, p.line});
  *origin = plan.e_origin();
  return out;
}

}  // namespace

TEST(Resume, TheStateReadsBackExactly) {
  const std::string path = mmprint::testing::temp_path("part.gcode.resume");
  runtime::ResumePoint p;
  p.line = 1234;
  p.layer = 12;
  p.nozzle = Eigen::Vector3d(0.0125, -0.27025, 0.0023);
  p.e = 0.512301;
  runtime::write_resume(path, "/some/where/part.gcode", p);
  const runtime::ResumePoint q = runtime::read_resume(path, "elsewhere/part.gcode");
  EXPECT_EQ(q.line, 1234u);
  EXPECT_EQ(q.layer, 12);
  EXPECT_TRUE(q.exact);
  EXPECT_LT((q.nozzle - p.nozzle).norm(), 1e-9);
  EXPECT_NEAR(q.e, p.e, 1e-9);
  EXPECT_EQ(runtime::resume_path("a/part.gcode"), "a/part.gcode.resume");
}

TEST(Resume, AStateThatIsNotOneIsRefusedAtItsPlace) {
  const std::string good = "file: part.gcode\nline: 7\nlayer: 0\nnozzle: [1, 2, 3]\ne: 4\n";
  EXPECT_EQ(error_of(good), "");
  EXPECT_NE(
      error_of(good, "other.gcode").find("is the state of 'part.gcode', not of 'other.gcode'"),
      std::string::npos);
  EXPECT_NE(error_of("file: part.gcode\nline: 0\nlayer: 0\nnozzle: [1, 2, 3]\ne: 4\n")
                .find(":2:7: error: line: expected a line number"),
            std::string::npos)
      << error_of("file: part.gcode\nline: 0\nlayer: 0\nnozzle: [1, 2, 3]\ne: 4\n");
  EXPECT_NE(error_of("file: part.gcode\nline: 7\nlayer: 0\nnozzle: [1, 2]\ne: 4\n")
                .find("nozzle: expected [x, y, z] in mm"),
            std::string::npos);
  EXPECT_NE(error_of("file: part.gcode\nline: 7\nlayer: 0\nnozzle: [1, 2, 3]\n").find("has no e"),
            std::string::npos);
  EXPECT_NE(error_of("file: part.gcode\nline: 7\nlayer: 0\nnozzle: [1, x, 3]\ne: 4\n")
                .find("nozzle: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of("[1, 2").find("state.resume"), std::string::npos);
  EXPECT_NE(error_of("- 1\n").find("expected a mapping"), std::string::npos);
}

TEST(Resume, TheJobGoesOnFromThePointLiftedPrimedAndNothingBeforeIt) {
  Config c = default_config();
  c.part.origin = {0.0, -0.275, 0.0047};
  // Stopped half-way along line 6: at X5 (G-code), 0.5 mm of filament into it.
  runtime::ResumePoint at;
  at.line = 6;
  at.nozzle = Eigen::Vector3d(0.005, -0.275, 0.0047 + 0.3e-3);
  at.e = 0.5e-3;
  double origin = 0;
  const std::vector<Period> plan = plan_of(c, at, &origin);
  ASSERT_GT(plan.size(), 10u);
  EXPECT_NEAR(origin, at.e - c.print.pause_retract, 1e-12);
  EXPECT_NEAR(plan.front().e, 0.0, 1e-12);  // the plan's e from the prime's start
  // Before the first filament pushed: up to pause_lift above the point, never lower while
  // away from it; the prime where the point is.
  double top = 0;
  std::size_t primed = 0;
  for (std::size_t i = 0; i < plan.size() && plan[i].e <= 1e-12; ++i) {
    top = std::max(top, plan[i].nozzle.z());
    primed = i + 1;
  }
  EXPECT_NEAR(top, at.nozzle.z() + c.print.pause_lift, 1e-6);
  ASSERT_LT(primed, plan.size());
  EXPECT_LT((plan[primed].nozzle - at.nozzle).norm(), 1e-6);
  // Then every period extruding lies on the rest of the job (X5 → X10 on line 6, lines 7, 8),
  // none on the half of line 6 printed before; the filament in all: the prime and 2.5 mm.
  for (std::size_t i = primed; i < plan.size(); ++i) {
    if (plan[i].line == 6) {
      EXPECT_GE(plan[i].nozzle.x(), 0.005 - 1e-9) << i;
    }
    EXPECT_GE(plan[i].line, 6u);
  }
  EXPECT_NEAR(plan.back().e, c.print.pause_retract + 2.5e-3, 1e-9);
}

TEST(Resume, FromALineStartsAtItsFirstMove) {
  Config c = default_config();
  c.part.origin = {0.0, -0.275, 0.0047};
  runtime::ResumePoint at;
  at.line = 7;
  at.exact = false;
  double origin = 0;
  const std::vector<Period> plan = plan_of(c, at, &origin);
  EXPECT_NEAR(origin, 1e-3 - c.print.pause_retract, 1e-12);  // line 6's filament done
  EXPECT_NEAR(plan.back().e, c.print.pause_retract + 2e-3, 1e-9);
  for (const Period& p : plan) EXPECT_NE(p.line, 6u);
}

TEST(Resume, APointPastTheLastMoveIsRefused) {
  const Config c = default_config();
  runtime::ResumePoint at;
  at.line = 99;
  at.exact = false;
  double origin = 0;
  try {
    plan_of(c, at, &origin);
    FAIL() << "resumed past the end";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("part.gcode:99:1: error: the job cannot go on from here"),
              std::string::npos)
        << e.what();
  }
}
