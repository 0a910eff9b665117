// The mmprint binary as a user meets it: exit codes, messages, --help, atomic outputs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "testing.hpp"

namespace fs = std::filesystem;
using mmprint::testing::read_file;

namespace {

using Result = mmprint::testing::CommandResult;

Result sh(const std::string& args, const std::string& stdin_text = "") {
  return mmprint::testing::run_command(std::string(MMPRINT_BINARY) + " " + args, stdin_text);
}

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mmprint_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

const std::string kCube = std::string(MMPRINT_SOURCE_DIR) + "/examples/parts/cube20.gcode";

}  // namespace

TEST(Cli, HelpOnEveryCommand) {
  for (const char* c :
       {"--help", "check --help", "config --help", "config show --help", "config check --help",
        "dry-run --help", "plot --help", "print --help", "sim --help", "replay --help"}) {
    const Result r = sh(c);
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c << ": " << r.out;
  }
  EXPECT_NE(sh("--help").out.find("check"), std::string::npos);
  EXPECT_EQ(sh("--version").out.substr(0, 8), "mmprint ");
}

TEST(Cli, UsageErrorsExitOne) {
  EXPECT_EQ(sh("").code, 1);
  EXPECT_EQ(sh("frobnicate").code, 1);
  EXPECT_EQ(sh("check").code, 1);
  EXPECT_EQ(sh("check a.gcode --no-such-flag").code, 1);
}

TEST(Cli, PrintSaysWhereAndRefusesWhatDoesNotGoTogether) {
  const std::string part = std::string(MMPRINT_SOURCE_DIR) + "/examples/parts/cube20.gcode";
  Result r = sh("print " + part);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--port DEV"), std::string::npos) << r.err;
  r = sh("print " + part + " --sim --port /dev/null");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not both"), std::string::npos) << r.err;
  r = sh("print " + part + " --port /dev/null --fast");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--fast goes with --sim"), std::string::npos) << r.err;
  // A port that is not there: exit 3, the port named.
  r = sh("print -q " + part + " --port /nonexistent/ttyACM9");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("/nonexistent/ttyACM9: error: cannot open the port"), std::string::npos)
      << r.err;
  // Not a serial port at all.
  r = sh("print -q " + part + " --port /dev/null");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("/dev/null: error: cannot open the port"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is it a serial port?"), std::string::npos) << r.err;
  // A terminal with nothing behind it: no answer, exit 3.
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string silent = ::ptsname(master);
  r = sh("print -q " + part + " --port " + silent);
  ::close(master);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find(silent + ": error: no answer from a bridge within 3 s"), std::string::npos)
      << r.err;
  // A sim link over an existing regular file is refused.
  const fs::path f = temp("not_a_link");
  std::ofstream(f) << "x";
  r = sh("sim --pty-link " + f.string() + " --seconds 1");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("exists and is not a symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(f.string()), "x");
}

TEST(Cli, M112StopsEveryMotorWhereTheFileSaysSo) {
  const fs::path g = temp("m112.gcode");
  std::ofstream(g) << "G1 X100 Y100 Z5 F3000\nG1 X101 Y100 F600\nM112\nG1 X110 Y100\n";
  const Result r = sh("print -q --sim --fast " + g.string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("M112 at line 3: emergency stop"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stopped after line 2"), std::string::npos) << r.err;
}

TEST(Cli, CheckABundledPart) {
  const Result r = sh("check " + kCube);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("PrusaSlicer"), std::string::npos);
  EXPECT_NE(r.out.find("layers"), std::string::npos);
  EXPECT_NE(r.out.find("print time"), std::string::npos);
  EXPECT_NE(r.out.find("on this robot (planned as dry-run plans it"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("for a Cartesian printer with these limits"), std::string::npos) << r.out;
  // Its skirt starts while the platform still drives from where it stood (the review's).
  EXPECT_NE(r.out.find("warnings        2"), std::string::npos) << r.out;
}

TEST(Cli, CheckSaysWhereThePlatformDrivesWhileTheNozzleExtrudes) {
  const Result r = sh("check " + kCube);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("platform        drives while the nozzle extrudes, in 2 stretches: 65.6 mm "
                       "of the 24.660 m extruded (0.3 %)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("lines 31–46: 62.7 mm extruded, the platform driving 162.7 mm"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("cameras         at least two targets of the map in view of both cameras "
                       "all along"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("cube20.gcode:31:1: warning: the nozzle extrudes 62.7 mm from here to line "
                       "46 while the platform drives 162.7 mm"),
            std::string::npos)
      << r.out;
  const Result strict = sh("check --strict " + kCube);
  EXPECT_EQ(strict.code, 2);
  EXPECT_NE(strict.err.find("cube20.gcode:31:1: error: the nozzle extrudes"), std::string::npos)
      << strict.err;
}

TEST(Cli, CheckSaysWhereThePartLeavesTheTargetMap) {
  // The cube 10 m away, out of the default room: the cameras lose the map on the way.
  const fs::path far = temp("far.yaml");
  std::ofstream(far) << "part:\n  origin: [10.0, -0.375, 0.0]\n";
  const Result r = sh("check --config " + far.string() + " " + kCube);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("cameras         fewer than two targets of the map in view, in 1 stretch: "
                       "odometry alone there"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("warning: the platform leaves the cameras' view of the target map here"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("drift expected by its end"), std::string::npos) << r.out;
  const Result blind = sh("check --no-vision " + kCube);
  EXPECT_EQ(blind.code, 0) << blind.err;
  EXPECT_NE(blind.out.find("cameras         none (vision.enabled 0, or --no-vision): odometry "
                           "alone, the platform rolling"),
            std::string::npos)
      << blind.out;
}

TEST(Cli, CheckFromStandardInput) {
  const Result r = sh("check -", "G1 X10 E1 F600\nG1 Y10 E2\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("<stdin>"), std::string::npos);
  EXPECT_NE(r.out.find("2: 2 extrude"), std::string::npos) << r.out;
}

TEST(Cli, BadGcodeExitsTwoWithThePlace) {
  const fs::path bad = temp("bad.gcode");
  std::ofstream(bad) << "G1 X1\nG1 X1.2.3\n";
  const fs::path out = temp("bad_moves.csv");
  const Result r = sh("check " + bad.string() + " --moves " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, bad.string() + ":2:4: error: bad number for X: '1.2.3'\n");
  EXPECT_FALSE(fs::exists(out)) << "no half-written output";
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().string().find("bad_moves.csv.tmp"), std::string::npos) << e.path();
  EXPECT_EQ(sh("check /nonexistent.gcode").code, 2);
}

TEST(Cli, StrictTurnsWarningsIntoErrors) {
  const fs::path f = temp("warn.gcode");
  std::ofstream(f) << "G1 X1\nM999\n";
  Result r = sh("check " + f.string());
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find(f.string() + ":2:1: warning: unknown command M999: ignored"),
            std::string::npos)
      << r.out;
  r = sh("check --strict " + f.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(":2:1: error: unknown command M999"), std::string::npos);
}

TEST(Cli, MovesCsvHasTheContractColumns) {
  const fs::path out = temp("cube_moves.csv");
  const Result r = sh("check -q " + kCube + " --moves " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "line,kind,x,y,z,e,feed");
  EXPECT_EQ(std::count(first.begin(), first.end(), ','), 6);
}

TEST(Cli, ConfigShowAndCheck) {
  Result r = sh("config show");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("arc_tolerance: 1.0e-05"), std::string::npos) << r.out;
  const fs::path good = temp("good.yaml");
  std::ofstream(good) << "part:\n  origin: [1, 2, 0]\n";
  r = sh("config show --config " + good.string());
  EXPECT_NE(r.out.find("origin: [1.0, 2.0, 0.0]"), std::string::npos) << r.out;
  EXPECT_EQ(sh("config check " + good.string()).code, 0);
  const fs::path bad = temp("bad.yaml");
  std::ofstream(bad) << "part:\n  orign: [1, 2, 0]\n";
  r = sh("config check " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad.string() + ":2:3: error: part.orign: unknown key"), std::string::npos)
      << r.err;
  r = sh("check " + kCube + " --config " + bad.string());
  EXPECT_EQ(r.code, 1);
  // The bundled example is valid, and its values are the ones shown.
  const std::string example =
      std::string(MMPRINT_SOURCE_DIR) + "/examples/robots/thesis_robot.yaml";
  EXPECT_EQ(sh("config check " + example).code, 0);
  r = sh("config show --config " + example);
  EXPECT_NE(r.out.find("origin: [0.3, -0.275, 0.0]"), std::string::npos) << r.out;
}

TEST(Cli, DryRunWritesTheCsvAndSaysWhatItDid) {
  const fs::path csv = temp("dry.csv");
  const Result r = sh("dry-run -q " + std::string(MMPRINT_SOURCE_DIR) +
                      "/tests/parts/ring_slic3r_dryrun.gcode -o " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* k :
       {"duration", "distance", "filament", "peak speed", "slowed", "tracking", "IK"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
  const std::string text = read_file(csv.string());
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "t,line,x_d,y_d,z_d,x,y,z,x_q,y_q,theta_q,rot_q,z_q,r_q,v,omega,rot_dot,z_dot,r_dot,"
            "beta_left,beta_right,beta_rot,beta_z,beta_r,e");
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 40000);
}

TEST(Cli, DryRunAtAnotherRate) {
  const fs::path csv = temp("rate.csv");
  const Result r = sh("dry-run -q --rate 250 " + std::string(MMPRINT_SOURCE_DIR) +
                      "/examples/thesis-trajectory.yaml -o " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = read_file(csv.string());
  // 65 s at 250 Hz: 16 251 rows (both ends) and the header.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 16252);
  EXPECT_NE(text.find("\n0.004,"), std::string::npos);
  EXPECT_EQ(sh("dry-run --rate 0 " + kCube + " -o " + temp("r0.csv").string()).code, 1);
  EXPECT_FALSE(fs::exists(temp("r0.csv")));
}

// One plan for every command: print refuses what dry-run refuses, at the same line — after
// the moves before it ran, every motor stopped.
TEST(Cli, PrintRefusesAMoveOutOfReachAsDryRunDoes) {
  const fs::path bad = temp("high.gcode"), truth = temp("high_truth.csv");
  std::ofstream(bad) << "G1 Z1 F600\nG1 X5 E1\nG1 Z160\nG1 X0\n";  // above the 150 mm stroke
  const Result r =
      sh("print -q --sim --fast --no-vision " + bad.string() + " --truth-log " + truth.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(bad.string() + ":3:1: error: the nozzle cannot reach z = 160.000 mm"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("all motors stopped"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(truth));  // the logs of what did run are written
}

TEST(Cli, DryRunOfBadGcodeLeavesNothing) {
  const fs::path bad = temp("bad.gcode"), csv = temp("bad.csv");
  std::ofstream(bad) << "G1 X1 F600\nG1 X2 Y3 E0.1\nG1 X1..2\n";
  const Result r = sh("dry-run " + bad.string() + " -o " + csv.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad.string() + ":3:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(csv));
  std::ofstream(bad) << "G1 Z1 F600\nG1 X5 E1\nG1 Z160\nG1 X0\n";  // above the 150 mm stroke
  const Result high = sh("dry-run " + bad.string() + " -o " + csv.string());
  EXPECT_EQ(high.code, 2);
  EXPECT_NE(high.err.find(bad.string() + ":3:1: error: the nozzle cannot reach z = 160.000 mm"),
            std::string::npos)
      << high.err;
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_EQ(sh("dry-run " + kCube).code, 1);  // -o is required
  EXPECT_EQ(sh("dry-run /nonexistent.gcode -o " + csv.string()).code, 2);
  EXPECT_FALSE(fs::exists(csv));
}

// -o naming a file the same run reads, or something that is not a regular file: refused
// before anything is written (exit 2, naming the output), and what was there is untouched.
TEST(Cli, AnOutputNeverReplacesAnInputOrANonRegularFile) {
  const fs::path part = temp("self.gcode"), fifo = temp("out.fifo"), dir = temp("out_dir");
  const std::string gcode = "G1 X1 F600\nG1 X2 E0.1\n";
  std::ofstream(part) << gcode;
  const fs::path link = temp("self_link.gcode");
  fs::remove(link);
  fs::create_hard_link(part, link);  // the same file under another name
  for (const std::string& args : {"dry-run " + part.string() + " -o " + part.string(),
                                  "dry-run " + part.string() + " -o " + link.string(),
                                  "check " + part.string() + " --moves " + part.string()}) {
    const Result r = sh(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("this run's input"), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(read_file(part.string()), gcode) << args;
  }
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(dir);
  const fs::path sym = temp("out_symlink.csv");
  fs::remove(sym);
  fs::create_symlink(part, sym);
  for (const fs::path& out : {fifo, dir, sym}) {
    const Result r = sh("dry-run " + part.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 2) << out << ": " << r.err;
    EXPECT_NE(r.err.find(out.string() + ": error: the output is a"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(fs::is_symlink(sym));
  EXPECT_EQ(read_file(part.string()), gcode);
  for (const auto& e : fs::directory_iterator(part.parent_path()))  // no temporary file left
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// A job that would run for weeks, or whose CSV would fill the disk, is refused before a byte
// is written or a motor moves (exit 2, naming the line and the figure); `check` warns about the
// feed and the dwells that make it so.
TEST(Cli, AJobTooLongOrTooLargeIsRefusedBeforeItRuns) {
  const fs::path slow = temp("slow.gcode"), dwells = temp("dwells.gcode"), csv = temp("slow.csv");
  std::ofstream(slow) << "G21\nG90\nG1 X1 F600\nG1 X11 F0.0001\nG1 X12 F600\n";  // 10 mm: 69 days
  {
    std::ofstream out(dwells);
    out << "G1 X1 F600\n";
    for (int i = 0; i < 1000; ++i) out << "G4 S1000\n";  // 11.6 days of dwells
  }
  fs::remove(csv);
  Result r = sh("dry-run " + slow.string() + " -o " + csv.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(slow.string() + ":4:1: error: the job reaches"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than gcode.max_job_duration (168 h 00 min 00 s)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(csv));
  r = sh("dry-run " + dwells.string() + " -o " + csv.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(dwells.string() + ":606:1: error: the job reaches"), std::string::npos)
      << r.err;  // the 605th dwell passes a week
  EXPECT_FALSE(fs::exists(csv));
  r = sh("print -q --sim --fast --no-vision " + slow.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(slow.string() + ":4:1: error: the job reaches"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("on the simulated robot"), std::string::npos) << "it ran: " << r.out;

  r = sh("check " + slow.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("F0.0001 is absurdly slow: a centimetre takes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dry-run and print refuse it"), std::string::npos) << r.out;
  r = sh("check " + dwells.string());
  EXPECT_NE(r.out.find("G4 dwell of 16 min 40 s is unusually long"), std::string::npos) << r.out;
  EXPECT_EQ(sh("check --strict " + slow.string()).code, 2);

  // Within a week, but 4.6 days at 10 kHz is 4 billion rows: about a terabyte of CSV.
  const fs::path days = temp("days.gcode");
  std::ofstream(days) << "G1 X1 F600\nG4 S80000\nG4 S80000\nG4 S80000\nG4 S80000\nG4 S80000\n";
  r = sh("dry-run " + days.string() + " --rate 10000 -o " + csv.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(csv.string() + ": error: the job's CSV would take about"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(csv));
}

TEST(Cli, JointSpaceFileErrorsNameTheirPlace) {
  const fs::path y = temp("bad.yaml"), csv = temp("j.csv");
  std::ofstream(y)
      << "trajectory: joint-space\npieces:\n  - {hold: 1}\n  - {duration: 1, rot_q: 0.5}\n";
  Result r = sh("dry-run " + y.string() + " -o " + csv.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(y.string() + ":4:"), std::string::npos) << r.err;  // too fast for rot_q
  EXPECT_NE(r.err.find("rot_q"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(csv));
  std::ofstream(y) << "pieces:\n  - {duration: 2, spin: 1}\n";
  r = sh("dry-run " + y.string() + " -o " + csv.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key 'spin'"), std::string::npos) << r.err;
}

TEST(Cli, PlotRunsItsOwnExecutable) {
  // `mmprint plot` hands over to mmprint-plot (OpenCV stays out of every other command).
  const fs::path csv = temp("plot.csv"), png = temp("plot.png"), bad = temp("plotbad.csv");
  ASSERT_EQ(sh("dry-run -q " + std::string(MMPRINT_SOURCE_DIR) +
               "/examples/thesis-trajectory.yaml -o " + csv.string())
                .code,
            0);
  Result r = sh("plot " + csv.string() + " -o " + png.string() + " --size 800x600");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_file(png.string()).substr(1, 3), "PNG");
  std::ofstream(bad) << "t,line\n0,1\n";
  r = sh("plot " + bad.string() + " -o " + temp("bad.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing column"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(temp("bad.png")));
  // A FIFO is refused before it is opened: the CSV is read twice, and the second opening
  // would wait for a writer that has gone (nothing writes to this one: it would hang).
  const fs::path fifo = temp("plot.fifo");
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  r = sh("plot " + fifo.string() + " -o " + temp("fifo.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(fifo.string() + ": error: not a regular file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(temp("fifo.png")));
  fs::remove(fifo);
}

TEST(Cli, ThesisExperimentOnTheSimulatorAndItsFigures) {
  // Section 4 of the issue end to end: the 65-s joint-space trajectory on the simulated robot,
  // its logs, and the figures 7-14 drawn from them through mmprint-plot.
  const fs::path log = temp("exp_log.csv"), truth = temp("exp_truth.csv"), png = temp("exp.png");
  Result r = sh("print -q " + std::string(MMPRINT_SOURCE_DIR) +
                "/examples/thesis-trajectory.yaml --sim --fast --log " + log.string() +
                " --truth-log " + truth.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = sh("plot " + log.string() + " --truth " + truth.string() + " -o " + png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("6 500 periods over 1 min 05 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("theta_q  measured - true"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(png.string()).substr(1, 3), "PNG");
}

// Under --sim the summary ends with a verdict against print.tolerance: within it exit 0,
// outside it exit 4 ("print fault"), naming what was missed. The 40-mm square that drives the
// platform, on odometry alone (measured: 1.099 mm RMS, 3.513 mm max), judged against a
// tolerance it meets and against ones it misses by RMS, by max, and by both.
TEST(Cli, PrintOnTheSimulatorEndsWithAVerdict) {
  const fs::path square = temp("square40_verdict.gcode");
  std::ofstream(square) << "G21\nG90\nM83\nG1 Z0.3 F600\nG1 X80 Y80 F3000\n"
                           "G1 X120 Y80 E2 F1800\nG1 X120 Y120 E2\nG1 X80 Y120 E2\nG1 X80 Y80 E2\n";
  const auto with = [&](const std::string& tolerance) {
    const fs::path cfg = temp("tolerance.yaml");
    std::ofstream(cfg) << "print:\n  tolerance: " << tolerance << "\n";
    return sh("print -q --sim --fast --no-vision --config " + cfg.string() + " " + square.string());
  };
  Result r = with("{rms: 1.4e-3, max: 4.4e-3}");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("verdict         within tolerance: rms 1.099 ≤ 1.400 mm, max 3.513 ≤ "
                       "4.400 mm (print.tolerance)"),
            std::string::npos)
      << r.out;
  r = with("{rms: 0.9e-3, max: 4.4e-3}");
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("square40_verdict.gcode: print fault: the true nozzle missed "
                       "print.tolerance while extruding: rms 1.099 > 0.900 mm\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("OUTSIDE TOLERANCE: rms 1.099 > 0.900 mm (print.tolerance)"),
            std::string::npos)
      << r.out;
  r = with("{rms: 1.4e-3, max: 2.8e-3}");
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("max 3.513 > 2.800 mm"), std::string::npos) << r.err;
  r = with("{rms: 0.3e-3, max: 1e-3}");  // the defaults
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("rms 1.099 > 0.300 mm and max 3.513 > 1.000 mm"), std::string::npos)
      << r.err;
  // An RMS above the maximum is no tolerance: refused, naming the key.
  r = with("{rms: 2e-3, max: 1e-3}");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("print.tolerance.rms"), std::string::npos) << r.err;
}

// A following error with nobody at the terminal: the print pauses (lifted, retracted), then
// stops as a print fault, exit 4, naming the line and the error — and the verdict is not
// given for a print that did not end.
TEST(Cli, AFollowingErrorUnattendedIsAPrintFault) {
  const fs::path square = temp("square40_fault.gcode");
  std::ofstream(square) << "G21\nG90\nM83\nG1 Z0.3 F600\nG1 X80 Y80 F3000\n"
                           "G1 X120 Y80 E2 F1800\nG1 X120 Y120 E2\nG1 X80 Y120 E2\nG1 X80 Y80 E2\n";
  const fs::path cfg = temp("following.yaml");
  std::ofstream(cfg) << "print: {max_following_error: 1.0e-5}\n";
  const Result r =
      sh("print -q --sim --fast --no-vision --config " + cfg.string() + " " + square.string());
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("square40_fault.gcode: print fault: following error at line 6: the nozzle "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("stopped after line 6, the nozzle lifted and the filament retracted"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("verdict"), std::string::npos) << r.out;
}

TEST(Cli, PrintOnTheSimulatorSeesWithItsCameras) {
  // The default configuration has the cameras and the map: print --sim uses them (in
  // mmprint-vision, which mmprint hands over to), unless --no-vision. A 40-mm square that
  // drives the platform (20 s: 300 frame pairs).
  const fs::path square = temp("square40.gcode");
  std::ofstream(square) << "G21\nG90\nM83\nG1 Z0.3 F600\nG1 X80 Y80 F3000\n"
                           "G1 X120 Y80 E2 F1800\nG1 X120 Y120 E2\nG1 X80 Y120 E2\nG1 X80 Y80 E2\n";
  const std::string part = square.string();
  // Its figures are not this test's (the verdict's below): a print outside print.tolerance
  // still shows its cameras, and exits 4.
  Result r = sh("print -q --sim --fast " + part);
  ASSERT_TRUE(r.code == 0 || r.code == 4) << r.code << r.err;
  EXPECT_NE(r.out.find("verdict"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cameras"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("poses from"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("poses fused"), std::string::npos) << r.out;
  r = sh("print -q --sim --fast --no-vision " + part);
  ASSERT_TRUE(r.code == 0 || r.code == 4) << r.code << r.err;
  EXPECT_EQ(r.out.find("poses fused"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("odometry alone"), std::string::npos) << r.out;
  // vision.enabled: 0 in the configuration does the same.
  const fs::path cfg = temp("no_vision.yaml");
  std::ofstream(cfg) << "vision:\n  enabled: 0\n";
  r = sh("print -q --sim --fast --config " + cfg.string() + " " + part);
  ASSERT_TRUE(r.code == 0 || r.code == 4) << r.code << r.err;
  EXPECT_NE(r.out.find("odometry alone"), std::string::npos) << r.out;
  // A real robot's cameras that cannot be opened: named, before the robot is touched.
  const fs::path real = temp("real_cameras.yaml");
  std::ofstream(real) << "vision:\n  cameras:\n    left: {source: /nonexistent/l.avi}\n"
                         "    right: {source: /nonexistent/r.avi}\n";
  r = sh("print -q --config " + real.string() + " --port /dev/null " + part);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("vision.cameras.left.source: error: cannot open '/nonexistent/l.avi'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("/dev/null"), std::string::npos) << r.err;  // the port not even tried
}

TEST(Cli, MmprintItselfLoadsNoImageLibrary) {
  // OpenCV is for the commands that draw (mmprint-plot) or see (mmprint-vision);
  // every other command would load its twenty-odd libraries at start-up. (Issue 6's replay
  // had pulled it in through the plot's CSV reader.)
  const std::string cmd = "ldd " + std::string(MMPRINT_BINARY);
  std::FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  ASSERT_EQ(::pclose(p), 0) << out;
  EXPECT_NE(out.find("libc.so"), std::string::npos) << out;  // ldd did list the libraries
  EXPECT_EQ(out.find("libopencv"), std::string::npos) << out;
  EXPECT_EQ(out.find("libcairo"), std::string::npos) << out;  // the plots are mmprint-plot's
  const std::string vision = fs::path(MMPRINT_BINARY).parent_path() / "mmprint-vision";
  EXPECT_TRUE(fs::exists(vision)) << "print --sim hands over to " << vision;
}

namespace {
// A truth log's rows: t, x_q … r_q, x, y, z, e.
std::vector<std::vector<double>> truth_rows(const fs::path& csv) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(read_file(csv.string()));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string x; std::getline(cells, x, ',');) v.push_back(std::stod(x));
    rows.push_back(std::move(v));
  }
  return rows;
}
}  // namespace

TEST(Cli, APrintStoppedWithSigintResumesWithTheWholePartOnce) {
  // A 20-mm square, twelve layers, where the nozzle stands; printed with the cameras (90 s
  // simulated), stopped by SIGINT part-way, then resumed from FILE.resume. The two truths
  // together: every point of the path printed (no gap over 1 mm), none printed twice (over
  // 1 mm), every extruding sample within print.tolerance.max of the path.
  const fs::path part = temp("resume_square.gcode");
  {
    std::ofstream g(part);
    g << "G21\nG90\nM83\nM104 S200\nG1 Z0.3 F600\nG1 X-10 Y-10 F3000\n";
    for (int layer = 0; layer < 12; ++layer)
      g << "G1 Z" << 0.3 + 0.2 * layer << " F600\n"
        << "G1 X10 Y-10 E0.8 F900\nG1 X10 Y10 E0.8\nG1 X-10 Y10 E0.8\nG1 X-10 Y-10 E0.8\n";
  }
  const fs::path cfg = temp("resume_here.yaml");
  std::ofstream(cfg) << "part:\n  origin: [0.0, -0.275, 0.0047]\n";
  const fs::path t1 = temp("resume_T1.csv"), t2 = temp("resume_T2.csv");
  const fs::path state = fs::path(part.string() + ".resume");
  fs::remove(state);
  const auto print_at = [&](bool fast) {
    return std::string(MMPRINT_BINARY) + " print -q --sim" + (fast ? " --fast" : "") +
           " --config " + cfg.string() + " " + part.string();
  };
  // The first run in real time, stopped 40 s in (of its 90): the simulator paces itself by the
  // clock, so a loaded or sanitized build stops at the same place, where at --fast a fixed
  // sleep stopped wherever the machine had got to (in CI's sanitized suite, 47 samples in).
  const Result first = mmprint::testing::run_command(
      "{ " + print_at(false) + " --truth-log " + t1.string() +
      " & p=$!; sleep 40; kill -INT $p; wait $p; }");
  ASSERT_EQ(first.code, 130) << first.err;
  ASSERT_TRUE(fs::exists(state)) << first.err;
  EXPECT_NE(first.err.find("--resume"), std::string::npos) << first.err;
  const Result second =
      mmprint::testing::run_command(print_at(true) + " --resume --truth-log " + t2.string());
  EXPECT_EQ(second.code, 0) << second.err << second.out;

  // The path: each layer's square, sampled every 0.25 mm.
  const double z0 = 0.0047 + 0.3e-3;
  std::vector<Eigen::Vector3d> path;
  for (int layer = 0; layer < 12; ++layer)
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < 80; ++k) {
        const double u = -0.010 + 0.020 * k / 80.0;
        const double x = side == 0 ? u : side == 1 ? 0.010 : side == 2 ? -u : -0.010;
        const double y = side == 0 ? -0.010 : side == 1 ? u : side == 2 ? 0.010 : -u;
        path.emplace_back(x, -0.275 + y, z0 + 0.2e-3 * layer);
      }
  // Each run's extruding samples (the truth's filament pushed since the row before).
  std::vector<Eigen::Vector3d> printed[2];
  for (int run = 0; run < 2; ++run) {
    const auto rows = truth_rows(run == 0 ? t1 : t2);
    ASSERT_GT(rows.size(), 100u);
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (rows[i][10] > rows[i - 1][10] + 1e-9)
        printed[run].emplace_back(rows[i][7], rows[i][8], rows[i][9]);
    ASSERT_GT(printed[run].size(), 200u) << run;  // stopped part-way, not at an end
  }
  // Each extruding sample marks the path's sample nearest it (0.15 mm apart at 15 mm/s: every
  // one passed is marked); a loop's last sample and its first share a corner, as they would
  // without a stop.
  std::vector<int> covered[2] = {std::vector<int>(path.size()), std::vector<int>(path.size())};
  for (int run = 0; run < 2; ++run)
    for (const auto& s : printed[run]) {
      std::size_t best = 0;
      double d = 1e9;
      for (std::size_t i = 0; i < path.size(); ++i)
        if (const double di = (s - path[i]).norm(); di < d) d = di, best = i;
      if (d < 0.5e-3) covered[run][best] = 1;
    }
  int missed = 0, twice = 0, worst_gap = 0, gap = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const bool a = covered[0][i], b = covered[1][i];
    gap = a || b ? 0 : gap + 1;
    worst_gap = std::max(worst_gap, gap);
    missed += !(a || b);
    twice += a && b;
  }
  // 0.25 mm a sample: no run of 4 unprinted (1 mm), at most 4 printed by both (measured: 2,
  // about the point the print went on from).
  EXPECT_LT(worst_gap, 4) << missed << " samples missed";
  EXPECT_LE(twice, 4);
  double worst = 0;
  for (int run = 0; run < 2; ++run)
    for (const auto& s : printed[run]) {
      double d = 1e9;
      for (const auto& p : path) d = std::min(d, (s - p).norm());
      worst = std::max(worst, d);
    }
  EXPECT_LT(worst, 1e-3);
}
