// The host's link (drivers/bridge_link) against the bridge's own logic (protocol/bridge_core,
// the firmware's code) on a register-level stand-in for the three MD25 boards, through a
// simulated serial line: the session comes up, every command is applied exactly once and in
// order whatever the line does, the encoders arrive unwrapped, the watchdog stops the motors
// when the host goes silent, and a bridge that restarts is noticed.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/protocol/bridge_core.hpp"
#include "serial_line.hpp"

using namespace mmprint;
using mmprint::testing::Faults;
using mmprint::testing::Line;

namespace {

// Three boards' registers. Each write of the speed registers is logged; the encoders advance
// by `counts_per_write` at every such write (so that they wrap the 16 bits the link unwraps).
class FakeBus : public protocol::Md25Bus {
 public:
  std::array<std::array<std::uint8_t, 17>, 3> reg{};
  std::array<std::int32_t, 5> encoder{};
  std::vector<std::array<std::uint8_t, 5>> speeds;  // β after each board-0 speed write
  std::int32_t counts_per_write = 0;
  bool board2_missing = false;

  bool write(std::uint8_t b, std::uint8_t r, const std::uint8_t* d, std::uint8_t n) override {
    if (b == 2 && board2_missing) return false;
    for (std::uint8_t i = 0; i < n; ++i) {
      if (r + i == 16 && d[i] == 0x20) {  // reset encoders
        for (int m = 0; m < 5; ++m)
          if (board_of(m) == b) encoder[static_cast<std::size_t>(m)] = 0;
      } else {
        reg[b][r + i] = d[i];
      }
    }
    if (r == 0 && b == 2) {  // the last board of a set_beta: log the five bytes
      speeds.push_back({reg[0][0], reg[0][1], reg[1][0], reg[2][0], reg[2][1]});
      for (auto& e : encoder) e += counts_per_write;
    }
    return true;
  }
  bool read(std::uint8_t b, std::uint8_t r, std::uint8_t* d, std::uint8_t n) override {
    if (b == 2 && board2_missing) return false;
    for (std::uint8_t i = 0; i < n; ++i) {
      const int at = r + i;
      if (at >= 2 && at <= 9) {
        const int m = motor_of(b, at >= 6 ? 1 : 0);
        const auto v =
            static_cast<std::uint32_t>(m >= 0 ? encoder[static_cast<std::size_t>(m)] : 0);
        d[i] = static_cast<std::uint8_t>(v >> (8 * (3 - (at - 2) % 4)));
      } else if (at == 10) {
        d[i] = 124;
      } else if (at == 13) {
        d[i] = 10;
      } else {
        d[i] = reg[b][static_cast<std::size_t>(at)];
      }
    }
    return true;
  }
  static int board_of(int m) { return m < 2 ? 0 : m == 2 ? 1 : 2; }
  static int motor_of(int b, int which) {
    if (b == 0) return which;
    if (b == 1) return which == 0 ? 2 : -1;
    return 3 + which;
  }
};

// A command numbered i, recoverable from its bytes.
drivers::MotorCommand numbered(int i) {
  drivers::MotorCommand c;
  c.beta = {static_cast<std::uint8_t>(i & 0xFF), static_cast<std::uint8_t>((i >> 8) & 0xFF), 129,
            130, 131};
  return c;
}
int number_of(const std::array<std::uint8_t, 5>& b) { return b[0] | (b[1] << 8); }

// The numbered commands among the bus's speed writes (the bridge's own stops left out).
std::vector<int> commands_applied(const FakeBus& bus) {
  std::vector<int> out;
  for (const auto& b : bus.speeds)
    if (b[2] == 129 && b[3] == 130 && b[4] == 131) out.push_back(number_of(b));
  return out;
}

struct Rig {
  FakeBus bus;
  protocol::BridgeSetup setup;
  std::unique_ptr<protocol::BridgeCore> bridge;
  drivers::BridgeLink link;
  Line down, up;
  int now = 0;
  bool host_alive = true;
  std::vector<std::uint8_t> sent;  // every byte the host put on the line

  explicit Rig(const Faults& f = {}, unsigned seed = 1)
      : setup{{1, 2, 3}, 200}, link(), down(f, seed, 1), up(f, seed + 7, 1) {
    bridge = std::make_unique<protocol::BridgeCore>(bus, setup);
    bridge->start(0, protocol::kResetPowerOn);
  }
  // One millisecond of both sides.
  void step() {
    if (host_alive) {
      std::uint8_t out[256];
      while (!down.busy(now)) {
        const std::size_t n = link.output(out, sizeof out, static_cast<std::uint32_t>(now));
        if (n == 0) break;
        sent.insert(sent.end(), out, out + n);
        down.send(out, n, now);
      }
    }
    for (const std::uint8_t b : down.arrive(now))
      bridge->receive(b, static_cast<std::uint32_t>(now));
    bridge->tick(static_cast<std::uint32_t>(now));
    std::uint8_t frame[protocol::kMaxFrame];
    while (!up.busy(now)) {
      const std::uint8_t n = bridge->transmit(frame, static_cast<std::uint32_t>(now));
      if (n == 0) break;
      up.send(frame, n, now);
    }
    const std::vector<std::uint8_t> in = up.arrive(now);
    if (host_alive && !in.empty())
      link.on_bytes(in.data(), in.size(), static_cast<std::uint32_t>(now));
    ++now;
  }
  void run(int ms) {
    for (int i = 0; i < ms; ++i) step();
  }
};

}  // namespace

TEST(BridgeLink, ConnectsAndConfiguresTheBoards) {
  Rig r;
  drivers::BoardSettings s;
  s.acceleration = 5;
  s.regulation = false;
  r.link.configure(s);
  r.run(100);
  const drivers::LinkHealth h = r.link.health();
  ASSERT_TRUE(h.connected);
  ASSERT_TRUE(h.bridge.has_value());
  EXPECT_EQ(h.bridge->firmware[0], 1);
  EXPECT_EQ(h.bridge->firmware[2], 3);
  EXPECT_EQ(h.bridge->boards_found, 0b111);
  EXPECT_EQ(h.bridge->watchdog_ms, 200);
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(r.bus.reg[b][15], 0) << "mode";
    EXPECT_EQ(r.bus.reg[b][14], 5) << "acceleration";
  }
  ASSERT_TRUE(h.status.has_value());  // polled at once
  EXPECT_EQ(h.status->battery_dv[0], 124);
  EXPECT_TRUE(h.status->flags & protocol::kResetPowerOn);
}

TEST(BridgeLink, EveryCommandOnceInOrderAndTheEncodersUnwrapped) {
  Rig r;
  r.bus.counts_per_write = 1000;  // the 16-bit counters wrap every 33 commands
  r.link.configure({});
  r.run(50);
  const int n = 500;
  std::int64_t last_count = 0;
  int readings = 0;
  drivers::Telemetry t;
  for (int i = 1; i <= n; ++i) {
    r.link.write(numbered(i));
    r.run(10);
    if (r.link.read(t)) {
      EXPECT_GE(t.encoders[0], last_count);
      last_count = t.encoders[0];
      ++readings;
    }
  }
  r.run(200);
  const std::vector<int> applied = commands_applied(r.bus);
  ASSERT_EQ(applied.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ASSERT_EQ(applied[static_cast<std::size_t>(i)], i + 1);
  EXPECT_EQ(r.bridge->stats().commands, static_cast<std::uint32_t>(n));
  r.link.read(t);                      // the last, if it came after the loop
  EXPECT_EQ(t.encoders[0], 1000 * n);  // 500 000 counts through a 16-bit field
  EXPECT_EQ(t.encoders[4], 1000 * n);
  EXPECT_GT(readings, n - 5);
  const drivers::LinkHealth h = r.link.health();
  EXPECT_EQ(h.commands_sent, static_cast<std::uint64_t>(n));
  EXPECT_EQ(h.commands_applied, static_cast<std::uint64_t>(n));
  EXPECT_EQ(h.session.resent, 0u);
  // The bridge's clock, unwrapped to seconds, advanced with the commands: ~5 s.
  EXPECT_NEAR(t.time, 5.0, 0.1);
}

TEST(BridgeLink, FaultyLineLosesNoCommandAndAppliesNoneTwice) {
  Faults all;
  all.byte_loss = 0.01;
  all.bit_error = 0.001;
  all.burst_every_ms = 1100;
  all.stall_every_ms = 2700;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Rig r(all, seed);
    r.link.configure({});
    r.run(300);
    ASSERT_TRUE(r.link.connected()) << seed;
    const int n = 1000;
    for (int i = 1; i <= n; ++i) {
      r.link.write(numbered(i));
      r.run(10);
    }
    r.run(3000);
    const drivers::LinkHealth h = r.link.health();
    const std::vector<int> applied = commands_applied(r.bus);
    ASSERT_EQ(applied.size(), static_cast<std::size_t>(n))
        << "seed " << seed << ": overflow " << h.overflow << ", dropped " << h.commands_dropped
        << ", restarts " << h.bridge_restarts << ", watchdog stops "
        << r.bridge->stats().watchdog_stops << ", resent " << h.session.resent;
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(applied[static_cast<std::size_t>(i)], i + 1) << "seed " << seed;
    // The host's side of the count: every command handed over once and acknowledged; the
    // bridge's own count (in its telemetry datagrams, which are not resent) as far as the
    // last datagram that arrived.
    EXPECT_EQ(h.commands_sent, static_cast<std::uint64_t>(n));
    EXPECT_EQ(h.queued, 0u);
    EXPECT_EQ(r.bridge->stats().commands, static_cast<std::uint32_t>(n));
    EXPECT_LE(h.commands_applied, static_cast<std::uint64_t>(n));
    EXPECT_GE(h.commands_applied + 5, static_cast<std::uint64_t>(n));
    EXPECT_FALSE(h.overflow);
    EXPECT_GT(h.session.resent, 0u);
  }
}

TEST(BridgeLink, WatchdogStopsTheMotorsWhenTheHostFallsSilent) {
  Rig r;
  r.link.configure({});
  r.run(50);
  drivers::MotorCommand go;
  go.beta = {200, 60, 140, 150, 110};
  r.link.write(go);
  r.run(20);
  ASSERT_EQ(r.bus.reg[0][0], 200);
  r.host_alive = false;  // SIGKILL
  const int killed = r.now;
  while (r.bus.reg[0][0] != 128 && r.now < killed + 1000) r.run(1);
  const int stopped_after = r.now - killed;
  // 200 ms after the last frame the host got out (its heartbeats come every 50 ms): within
  // the 250 ms of the kill.
  EXPECT_GE(stopped_after, 140);
  EXPECT_LE(stopped_after, 250);
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(r.bus.reg[b][0], 128);
    EXPECT_EQ(r.bus.reg[b][1], 128);
  }
  EXPECT_EQ(r.bridge->stats().watchdog_stops, 1u);
}

// The watchdog is fed by new commands, not by traffic: a host that is alive but sends no
// command (stuck between two rows, its link still sending heartbeats and acks every 50 ms), or
// a command frame heard over and over, stops the motors 200 ms after the last new command.
TEST(BridgeLink, OnlyANewCommandFeedsTheWatchdog) {
  drivers::MotorCommand go;
  go.beta = {200, 60, 140, 150, 110};
  Rig w;  // alive: heartbeats, statuses and acks, no command
  w.link.configure({});
  w.run(50);
  w.link.write(go);
  w.run(20);
  ASSERT_EQ(w.bus.reg[0][0], 200);
  const int commanded = w.now;
  const std::size_t before = w.sent.size();
  while (w.bus.reg[0][0] != 128 && w.now < commanded + 2000) w.run(1);
  EXPECT_GE(w.now - commanded, 180);
  EXPECT_LE(w.now - commanded, 230);
  EXPECT_GT(w.sent.size(), before + 3) << "the host sent nothing: this tests nothing";
  EXPECT_EQ(w.bridge->stats().watchdog_stops, 1u);
  w.link.write(go);  // a new command moves it again
  w.run(20);
  EXPECT_EQ(w.bus.reg[0][0], 200);

  Rig d;  // a command frame replayed to the bridge every 20 ms
  d.link.configure({});
  d.run(50);
  d.sent.clear();
  d.link.write(go);
  d.run(5);
  const std::vector<std::uint8_t> frame = d.sent;  // the command's frame, as it went out
  d.run(15);
  ASSERT_EQ(d.bus.reg[0][0], 200);
  ASSERT_FALSE(frame.empty());
  d.host_alive = false;
  const int last = d.now;
  while (d.bus.reg[0][0] != 128 && d.now < last + 2000) {
    if ((d.now - last) % 20 == 0)
      for (const std::uint8_t b : frame) d.bridge->receive(b, static_cast<std::uint32_t>(d.now));
    d.run(1);
  }
  EXPECT_LE(d.now - last, 230);
  EXPECT_EQ(d.bridge->stats().commands, 1u) << "the replayed frame was applied again";
  EXPECT_EQ(d.bridge->stats().watchdog_stops, 1u);
}

TEST(BridgeLink, ABridgeThatRestartsIsNoticedAndTheLinkComesBack) {
  Rig r;
  r.link.configure({});
  r.run(50);
  for (int i = 1; i <= 50; ++i) {
    r.link.write(numbered(i));
    r.run(10);
  }
  // Power cycle: a new bridge, the boards stopped, counters kept by the boards.
  r.bridge = std::make_unique<protocol::BridgeCore>(r.bus, r.setup);
  r.bridge->start(static_cast<std::uint32_t>(r.now), protocol::kResetPowerOn);
  r.run(300);
  drivers::LinkHealth h = r.link.health();
  EXPECT_EQ(h.bridge_restarts, 1u);
  EXPECT_NE(h.last_error.find("restarted"), std::string::npos);
  ASSERT_TRUE(h.connected);
  const std::size_t before = commands_applied(r.bus).size();
  for (int i = 51; i <= 60; ++i) {
    r.link.write(numbered(i));
    r.run(10);
  }
  r.run(100);
  ASSERT_EQ(commands_applied(r.bus).size(), before + 10);
  EXPECT_EQ(commands_applied(r.bus).back(), 60);
}

TEST(BridgeLink, StopGoesFirstAndEmergencyStopLatches) {
  Rig r;
  r.link.configure({});
  r.run(50);
  r.host_alive = false;  // let commands pile up in the queue
  for (int i = 1; i <= 20; ++i) r.link.write(numbered(i));
  r.link.stop();
  EXPECT_EQ(r.link.health().commands_dropped, 20u);
  r.host_alive = true;
  r.run(100);
  ASSERT_FALSE(r.bus.speeds.empty());
  EXPECT_EQ(r.bus.speeds.back(), (std::array<std::uint8_t, 5>{128, 128, 128, 128, 128}));
  r.link.emergency_stop();
  r.run(50);
  EXPECT_TRUE(r.bridge->emergency_stopped());
  r.link.write(numbered(7));
  r.run(50);
  EXPECT_NE(r.link.health().last_error.find("emergency stop is latched"), std::string::npos);
  EXPECT_EQ(r.bus.reg[0][0], 128);
  r.link.configure({});  // clears it
  r.link.write(numbered(8));
  r.run(50);
  EXPECT_EQ(number_of(r.bus.speeds.back()), 8);
}

TEST(BridgeLink, AMissingBoardIsReported) {
  Rig r;
  r.bus.board2_missing = true;
  r.bridge = std::make_unique<protocol::BridgeCore>(r.bus, r.setup);
  r.bridge->start(0, 0);
  r.link.configure({});
  r.run(100);
  const drivers::LinkHealth h = r.link.health();
  ASSERT_TRUE(h.bridge.has_value());
  EXPECT_EQ(h.bridge->boards_found, 0b011);
  ASSERT_TRUE(h.status.has_value());
  EXPECT_TRUE(h.status->flags & (protocol::kBoardMissing0 << 2));
  r.link.write(numbered(3));
  r.run(50);
  EXPECT_NE(r.link.health().last_error.find("board 2 did not answer"), std::string::npos)
      << r.link.health().last_error;
}
