// The trajectory CSV's number writer and rows: round trips within half a unit of the last
// digit, no "-0", no trailing zeros, and rows that repeat (the copied columns) or cross the
// buffer's flush read back exactly like rows written afresh.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mmprint/core/atomic_file.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/runtime/trajectory_csv.hpp"
#include "testing.hpp"

using mmprint::runtime::TrajectoryCsv;
using mmprint::runtime::TrajectoryRow;
using mmprint::runtime::write_fixed;

namespace {
std::string fixed(double v, int d) {
  char buf[64];
  return std::string(buf, write_fixed(buf, v, d));
}
}  // namespace

TEST(TrajectoryCsv, FixedPointExamples) {
  EXPECT_EQ(fixed(0.25, 7), "0.25");
  EXPECT_EQ(fixed(-1.5, 7), "-1.5");
  EXPECT_EQ(fixed(12, 7), "12");
  EXPECT_EQ(fixed(-0.00000004, 7), "0");  // rounds to zero: no "-0"
  EXPECT_EQ(fixed(-0.00000005, 7), "-0.0000001");
  EXPECT_EQ(fixed(0.1234567, 7), "0.1234567");
  EXPECT_EQ(fixed(123456.000001, 6), "123456.000001");
  EXPECT_EQ(fixed(2e9, 7), "2000000000");  // beyond the fast path
  EXPECT_EQ(fixed(std::nan(""), 7), "nan");
}

TEST(TrajectoryCsv, FixedPointRoundTrips) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> mag(-9, 8.9);
  for (int d = 1; d <= 9; ++d) {
    for (int n = 0; n < 20000; ++n) {
      const double v = (rng() & 1 ? -1 : 1) * std::pow(10.0, mag(rng));
      const std::string s = fixed(v, d);
      const double back = std::strtod(s.c_str(), nullptr);
      ASSERT_LE(std::abs(back - v), 0.5 * std::pow(10.0, -d) * (1 + 1e-9) + std::abs(v) * 1e-15)
          << v << " → " << s;
      ASSERT_NE(s, "-0");
      if (s.find('.') != std::string::npos) {
        ASSERT_NE(s.back(), '0') << s;
      }
    }
  }
}

// Every fraction a 7-decimal column can show (0.0000001 … 0.9999999, in steps of 1e-7 over a
// stride that visits all digit positions), and then some whole parts, against printf's text.
TEST(TrajectoryCsv, FixedPointDigitsMatchPrintf) {
  char want[64];
  for (std::uint32_t f = 1; f < 10000000; f += 7) {
    for (const std::uint32_t whole : {0u, 3u, 41u, 999u, 4690u, 12345u}) {
      const double v = whole + f * 1e-7;
      std::snprintf(want, sizeof want, "%.7f", v);
      std::string w = want;
      while (w.back() == '0') w.pop_back();
      ASSERT_EQ(fixed(v, 7), w) << f;
    }
  }
  for (int d = 1; d <= 9; ++d) {
    for (const double v : {0.5, 0.1, 0.05, 0.123456789, 0.987654321, 0.999999999}) {
      std::snprintf(want, sizeof want, "%.*f", d, v);
      std::string w = want;
      while (w.back() == '0') w.pop_back();
      if (w.back() == '.') w.pop_back();
      ASSERT_EQ(fixed(v, d), w) << d << " " << v;
    }
  }
}

TEST(TrajectoryCsv, RepeatedAndFlushedRowsReadBackExactly) {
  const std::filesystem::path path =
      std::filesystem::path(mmprint::testing::temp_path("trajectory.csv"));
  std::vector<TrajectoryRow> rows;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  TrajectoryRow r;
  for (int i = 0; i < 20000; ++i) {  // ~3 MB: the 1 MiB buffer flushes a few times
    r.t = i * 0.01;
    r.line = static_cast<std::uint64_t>(i / 7);
    if (i % 3 != 0) {  // two rows in three change, the third repeats every column
      r.x_d = Eigen::Vector3d(u(rng), u(rng), 0.0002 * (i / 1000));
      r.x = r.x_d + Eigen::Vector3d::Constant(1e-6 * u(rng));
      for (int k = 0; k < 6; ++k) r.q[k] = u(rng);
      for (int k = 0; k < 5; ++k) r.eta[k] = i % 5 ? 0.0 : 0.01 * u(rng);
      r.e_mm = 0.01 * i;
    }
    rows.push_back(r);
  }
  {
    TrajectoryCsv csv(path.string());
    for (const TrajectoryRow& x : rows) csv.add(x);
    csv.commit();
    EXPECT_EQ(csv.rows(), rows.size());
  }
  std::istringstream in(mmprint::testing::read_file(path.string()));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, TrajectoryCsv::header());
  for (const TrajectoryRow& x : rows) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<double> f;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) f.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(f.size(), 25u) << line;
    const double q = 0.5e-7 * (1 + 1e-9);
    EXPECT_NEAR(f[0], x.t, q);
    EXPECT_EQ(f[1], static_cast<double>(x.line));
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[2 + k], x.x_d[k], q) << line;
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[5 + k], x.x[k], q) << line;
    for (int k = 0; k < 6; ++k) ASSERT_NEAR(f[8 + k], x.q[k], q) << line;
    for (int k = 0; k < 5; ++k) ASSERT_NEAR(f[14 + k], x.eta[k], q) << line;
    for (int k = 0; k < 5; ++k) ASSERT_EQ(f[19 + k], 128);
    ASSERT_NEAR(f[24], x.e_mm, 0.5e-6 * (1 + 1e-9));
  }
  EXPECT_FALSE(std::getline(in, line));
  std::filesystem::remove(path);
}

// The output file under every CSV: nothing under the target's name until commit(); a file
// long enough for the flusher (8-MiB chunks) reads back byte for byte; abandoned, it leaves
// no temporary file behind.
TEST(AtomicFile, AppearsOnlyWhenCommittedAndReadsBackWhole) {
  namespace fs = std::filesystem;
  const fs::path dir = mmprint::testing::temp_path("atomic_file");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "out.csv";
  std::string chunk(1 << 20, '\0');
  std::uint64_t sum = 0;
  {
    mmprint::AtomicFile out(target.string());
    for (int i = 0; i < 40; ++i) {  // 40 MiB: five of the flusher's chunks
      for (std::size_t k = 0; k < chunk.size(); ++k)
        chunk[k] = static_cast<char>('a' + (k * 7 + static_cast<std::size_t>(i)) % 26);
      out.write(chunk);
      for (const char c : chunk) sum += static_cast<unsigned char>(c);
      EXPECT_FALSE(fs::exists(target));
    }
    out.commit();
  }
  ASSERT_TRUE(fs::exists(target));
  const std::string back = mmprint::testing::read_file(target.string());
  ASSERT_EQ(back.size(), std::size_t{40} << 20);
  std::uint64_t back_sum = 0;
  for (const char c : back) back_sum += static_cast<unsigned char>(c);
  EXPECT_EQ(back_sum, sum);
  EXPECT_EQ(back.substr((std::size_t{39} << 20) + 1, 4), chunk.substr(1, 4));
  {
    mmprint::AtomicFile abandoned((dir / "gone.csv").string());
    for (int i = 0; i < 20; ++i) abandoned.write(chunk);  // the flusher running
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);  // out.csv alone: no gone.csv, no temporary file
  fs::remove_all(dir);
}

// The temporary file cannot be aimed elsewhere: its name is mkstemp's, so a symbolic link
// planted under the old predictable name (OUT.tmp-PID) is never followed, and a link, a FIFO
// or a directory under the target's own name is refused, as is the run's own input. The
// finished file has the mode a plain creation gives (0666 less the umask).
TEST(AtomicFile, CannotBeTurnedAgainstItsUser) {
  namespace fs = std::filesystem;
  const fs::path dir = mmprint::testing::temp_path("atomic_file_planted");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path victim = dir / "victim", target = dir / "out.csv";
  std::ofstream(victim) << "secret";
  fs::permissions(victim, fs::perms::owner_read | fs::perms::owner_write);
  const fs::path planted = dir / ("out.csv.tmp-" + std::to_string(::getpid()));
  fs::create_symlink(victim, planted);
  {
    mmprint::AtomicFile out(target.string());
    EXPECT_EQ(fs::path(out.temp_path()).parent_path(), dir);
    EXPECT_NE(out.temp_path(), target.string() + ".tmp-" + std::to_string(::getpid()));
    out.write("t,x\n");
    out.commit();
  }
  EXPECT_EQ(mmprint::testing::read_file(victim.string()), "secret");
  EXPECT_EQ(mmprint::testing::read_file(target.string()), "t,x\n");
  const mode_t mask = ::umask(022);
  ::umask(mask);
  EXPECT_EQ(static_cast<unsigned>(fs::status(target).permissions()) & 0777u, 0666u & ~mask);

  const fs::path link = dir / "link.csv", fifo = dir / "fifo.csv", sub = dir / "sub";
  fs::create_symlink(victim, link);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(sub);
  for (const fs::path& p : {link, fifo, sub}) {
    try {
      mmprint::AtomicFile out(p.string());
      ADD_FAILURE() << p << " was accepted as an output";
    } catch (const mmprint::Error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string() + ": error: the output is a"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_THROW(mmprint::AtomicFile(target.string(), {"-", "", target.string()}), mmprint::Error);
  EXPECT_EQ(mmprint::testing::read_file(target.string()), "t,x\n");
  // A link or a FIFO put in the target's place while the run wrote: refused at commit().
  {
    mmprint::AtomicFile out((dir / "late.csv").string());
    out.write("x\n");
    ASSERT_EQ(::mkfifo((dir / "late.csv").c_str(), 0600), 0);
    EXPECT_THROW(out.commit(), mmprint::Error);
  }
  EXPECT_TRUE(fs::is_fifo(dir / "late.csv"));
  EXPECT_TRUE(fs::is_symlink(planted));  // untouched
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path() != planted) {
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
  }
  fs::remove_all(dir);
}
