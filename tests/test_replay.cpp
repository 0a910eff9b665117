// `mmprint replay`'s CSV is read whole before the robot moves: a row that no dry run writes
// anywhere in it — a time that does not advance, a gap the bridge's watchdog would stop the
// motors in, a byte out of range, filament beyond any print — is refused naming its line, and
// the machine is never even connected. A good CSV is sent row by row, each once.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/runtime/replay.hpp"
#include "testing.hpp"

using namespace mmprint;

namespace {

// Counts what the replay does to it; time is what end_period() was given.
class RecordingMachine : public runtime::Machine {
 public:
  int connects = 0, writes = 0, stops = 0;
  double clock = 0;
  void connect(const drivers::BoardSettings&, drivers::Telemetry*) override { ++connects; }
  void write(const drivers::MotorCommand&) override { ++writes; }
  bool read(drivers::Telemetry&) override { return false; }
  void end_period(double T) override { clock += T; }
  double time() const override { return clock; }
  void stop(bool) override { ++stops; }
  void emergency_stop() override {}
  bool settle() override { return true; }
  std::string name() const override { return "the recording machine"; }
};

const char* kHeader = "t,line,beta_left,beta_right,beta_rot,beta_z,beta_r,e\n";
const char* kGood =
    "0,1,128,128,128,128,128,0\n"
    "0.01,1,140,140,128,128,128,0.01\n"
    "0.02,2,150,150,128,128,128,0.02\n";

std::string write_csv(const std::string& name, const std::string& rows) {
  const std::string path = mmprint::testing::temp_path(name);
  std::ofstream(path) << kHeader << rows;
  return path;
}

}  // namespace

TEST(Replay, SendsEveryRowOnceAndStops) {
  RecordingMachine m;
  const runtime::ReplayReport r =
      runtime::replay(write_csv("replay_good.csv", kGood), m, default_config(), {});
  EXPECT_EQ(r.rows, 3u);
  EXPECT_EQ(m.connects, 1);
  EXPECT_EQ(m.writes, 3);
  EXPECT_EQ(m.stops, 1);
  EXPECT_NEAR(m.clock, 0.02, 1e-12);
}

TEST(Replay, ABadRowAnywhereIsRefusedBeforeAnythingMoves) {
  const struct {
    const char* row;
    const char* says;
  } cases[] = {
      {"nan,3,128,128,128,128,128,0.02\n", "column 't': 'nan' is not a finite number"},
      {"0.015,3,128,128,128,128,128,0.02\n", "does not come after the row before"},
      {"100000,3,128,128,128,128,128,0.02\n", "the bridge stops every motor 0.200 s"},
      {"1e300,3,128,128,128,128,128,0.02\n", "the bridge stops every motor"},
      {"0.03,3,128,256,128,128,128,0.02\n", "beta_right = 256: not a byte"},
      {"0.03,3,128,128,128,128,127.5,0.02\n", "beta_r = 127.5: not a byte"},
      {"0.03,3,128,128,128,128,128,1e300\n", "e = 1e+300 mm: not a filament position"},
      {"0.03,3,128,128,128,128,128,-inf\n", "column 'e': '-inf' is not a finite number"},
      {"0.03,3,128,128,128,128,128,900\n", "more than one command carries"},
      {"0.03,-1,128,128,128,128,128,0.02\n", "line = -1: not a line number"},
  };
  for (const auto& c : cases) {
    RecordingMachine m;
    const std::string path = write_csv("replay_bad.csv", std::string(kGood) + c.row);
    try {
      runtime::replay(path, m, default_config(), {});
      ADD_FAILURE() << c.row << " was replayed";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":5:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
    EXPECT_EQ(m.connects, 0) << c.row;
    EXPECT_EQ(m.writes, 0) << c.row;
  }
}
