// Golden cases: tests/gcode/<case>.gcode must give exactly tests/gcode/<case>.expected (the
// item trace of testing::trace). MMPRINT_UPDATE_GOLDEN=1 rewrites the expected files; review
// the diff before committing it.
//
// Bad corpus: each tests/gcode/bad/<case>.gcode says on its first line
//   ; expect: LINE:COL: MESSAGE-START
// and must fail with exactly that place and a message that starts that way.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "testing.hpp"

namespace fs = std::filesystem;
using namespace mmprint;
using mmprint::testing::read_file;

namespace {

std::vector<fs::path> cases(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".gcode") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const fs::path kDir = fs::path(MMPRINT_TEST_DIR) / "gcode";

}  // namespace

TEST(Golden, EveryCaseMatches) {
  const bool update = std::getenv("MMPRINT_UPDATE_GOLDEN") != nullptr;
  const auto all = cases(kDir);
  ASSERT_GE(all.size(), 10u);
  for (const fs::path& p : all) {
    SCOPED_TRACE(p.filename().string());
    const std::string text = read_file(p.string());
    std::string got;
    try {
      const auto r = mmprint::testing::run(text);
      got = mmprint::testing::trace(r.items);
      for (const auto& d : r.diagnostics)
        got += fmt::format("{}:{} {}: {}\n", d.where.line, d.where.column,
                           d.severity == gcode::Diagnostic::Severity::note ? "note" : "warning",
                           d.message);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    fs::path expected = p;
    expected.replace_extension(".expected");
    if (update) {
      std::ofstream(expected, std::ios::binary) << got;
      continue;
    }
    ASSERT_TRUE(fs::exists(expected)) << expected << " is missing (MMPRINT_UPDATE_GOLDEN=1)";
    EXPECT_EQ(got, read_file(expected.string()));
  }
}

TEST(BadCorpus, EveryFileFailsWithItsMessage) {
  const auto all = cases(kDir / "bad");
  ASSERT_GE(all.size(), 20u);
  for (const fs::path& p : all) {
    SCOPED_TRACE(p.filename().string());
    const std::string text = read_file(p.string());
    const std::string prefix = "; expect: ";
    ASSERT_EQ(text.rfind(prefix, 0), 0u) << "the first line must be '; expect: LINE:COL: ...'";
    const std::size_t eol = text.find('\n');
    const std::string expect = text.substr(prefix.size(), eol - prefix.size());
    const bool strict = p.filename().string().rfind("strict_", 0) == 0;
    const std::string got = mmprint::testing::error_of(text, mmprint::testing::machine_frame_config(), strict);
    ASSERT_FALSE(got.empty()) << "no error";
    EXPECT_EQ(got.substr(0, expect.size()), expect) << "got: " << got;
  }
}

TEST(BadCorpus, LineLongerThan64KiB) {
  const std::string text = "G1 X1\n;" + std::string(70000, 'x') + "\nG1 X2\n";
  EXPECT_EQ(mmprint::testing::error_of(text), "2:65537: line longer than 65536 bytes");
}
