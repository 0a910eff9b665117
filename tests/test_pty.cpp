// The simulated bridge's pseudo-terminal and its link: a second simulator may not take over a
// link that leads to a terminal in use (it cut the first one's host off, then deleted the link
// on exit while the first still ran); a stale link is replaced; each removes only its own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>

#include "mmprint/core/error.hpp"
#include "mmprint/sim/pty.hpp"
#include "testing.hpp"

namespace fs = std::filesystem;

TEST(Pty, ALinkInUseIsRefusedAndAStaleOneReplaced) {
  const fs::path link = mmprint::testing::temp_path("robot.pty");
  fs::remove(link);
  {
    mmprint::sim::Pty first(link.string());
    ASSERT_TRUE(fs::is_symlink(link));
    const fs::path theirs = fs::read_symlink(link);
    try {
      mmprint::sim::Pty second(link.string());
      ADD_FAILURE() << "a link in use was taken over";
    } catch (const mmprint::DeviceError& e) {
      EXPECT_NE(std::string(e.what()).find("is in use: it links to " + theirs.string()),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(fs::read_symlink(link), theirs);  // untouched
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));     // removed by its owner
  fs::create_symlink("/dev/pts/no-such-terminal", link);  // a simulator that was killed
  {
    mmprint::sim::Pty again(link.string());
    EXPECT_EQ(fs::read_symlink(link).string(), again.slave_name());
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
}
