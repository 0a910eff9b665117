// The host's link (drivers/bridge_link) against the bridge's own logic (protocol/bridge_core,
// the firmware's code) on a register-level stand-in for the three MD25 boards, through a
// simulated serial line: the session comes up, set-points are applied in order and none twice
// whatever the line does (a newer one replacing one that waits), the extruder's steps arrive
// exact, the encoders unwrapped, the watchdog stops the motors when the host goes silent, only
// a line that carries nothing for long is lost, and a bridge that restarts is noticed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <random>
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

// The print head's stepper as the firmware drives it, reduced to its count: the steps due are
// made at the bridge's 20 000 a second; a stop returns those not made.
class FakeExtruder : public protocol::Extruder {
 public:
  std::int64_t made = 0;
  int due = 0;
  void add_steps(std::int16_t steps, std::uint16_t) override { due += steps; }
  std::int16_t stop() override {
    const int d = due;
    due = 0;
    return static_cast<std::int16_t>(d);
  }
  void ms() {  // 20 steps a millisecond at most
    const int n = std::clamp(due, -20, 20);
    made += n;
    due -= n;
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
  FakeExtruder extruder;
  protocol::BridgeSetup setup;
  std::unique_ptr<protocol::BridgeCore> bridge;
  drivers::BridgeLink link;
  Line down, up;
  int now = 0;
  bool host_alive = true;
  bool cut = false;                // the line carries nothing, either way
  int host_busy_until = 0;         // the host's thread does not run (a loaded machine)
  std::vector<std::uint8_t> held;  // what arrived for the host meanwhile, read when it runs
  std::vector<std::uint8_t> sent;  // every byte the host put on the line

  explicit Rig(const Faults& f = {}, unsigned seed = 1)
      : setup{{1, 2, 3}, 200}, link(), down(f, seed, 1), up(f, seed + 7, 1) {
    bridge = std::make_unique<protocol::BridgeCore>(bus, setup, &extruder);
    bridge->start(0, protocol::kResetPowerOn);
  }
  // One millisecond of both sides.
  void step() {
    const bool host_runs = host_alive && now >= host_busy_until;
    if (host_runs) {
      std::uint8_t out[256];
      while (!down.busy(now)) {
        const std::size_t n = link.output(out, sizeof out, static_cast<std::uint32_t>(now));
        if (n == 0) break;
        sent.insert(sent.end(), out, out + n);
        if (!cut) down.send(out, n, now);
      }
    }
    for (const std::uint8_t b : down.arrive(now))
      bridge->receive(b, static_cast<std::uint32_t>(now));
    bridge->tick(static_cast<std::uint32_t>(now));
    std::uint8_t frame[protocol::kMaxFrame];
    while (!up.busy(now)) {
      const std::uint8_t n = bridge->transmit(frame, static_cast<std::uint32_t>(now));
      if (n == 0) break;
      if (!cut) up.send(frame, n, now);
    }
    extruder.ms();
    const std::vector<std::uint8_t> in = up.arrive(now);
    if (host_alive) held.insert(held.end(), in.begin(), in.end());
    if (host_runs && !held.empty()) {
      link.on_bytes(held.data(), held.size(), static_cast<std::uint32_t>(now));
      held.clear();
    }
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

// The issue's line: 1 % of the bytes lost, 0.1 % of the bits flipped, a 50-byte burst and a
// 200-ms stall every so often.
static Faults issue_line(int burst_every_ms, int stall_every_ms) {
  Faults f;
  f.byte_loss = 0.01;
  f.bit_error = 0.001;
  f.burst_every_ms = burst_every_ms;
  f.stall_every_ms = stall_every_ms;
  return f;
}

// That line with set-points at 100 Hz: a set-point that waits is replaced by the next, so none
// queues behind its successors and the link never gives up; those that go are applied in
// order, none twice; and the extruder's running total arrives to the step, whatever was
// replaced or resent.
TEST(BridgeLink, AFaultyLineLowersTheRateAndLosesNoExtruderStep) {
  const Faults all = issue_line(1100, 2700);
  std::uint64_t replaced = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Rig r(all, seed);
    r.link.configure({});
    // Up within a second (a lost reset or answer costs an attempt, 250 ms; 20 seeds measured
    // 11 … 1 011 ms).
    while (!r.link.connected() && r.now < 1500) r.run(1);
    ASSERT_TRUE(r.link.connected()) << seed;
    const int n = 1000;
    std::int64_t total = 0;
    for (int i = 1; i <= n; ++i) {
      drivers::MotorCommand c = numbered(i);
      c.extruder = static_cast<std::int16_t>(i % 9 == 0 ? -40 : 7);  // retractions too
      total += c.extruder;
      r.link.write(c);
      r.run(10);
    }
    r.run(3000);
    const drivers::LinkHealth h = r.link.health();
    const std::vector<int> applied = commands_applied(r.bus);
    ASSERT_FALSE(applied.empty()) << seed;
    for (std::size_t k = 1; k < applied.size(); ++k)
      ASSERT_LT(applied[k - 1], applied[k]) << "seed " << seed << ": out of order or twice";
    EXPECT_EQ(applied.back(), n) << "seed " << seed << ": the last set-point did not arrive";
    EXPECT_EQ(h.commands_written, static_cast<std::uint64_t>(n));
    EXPECT_EQ(h.commands_sent + h.commands_replaced, static_cast<std::uint64_t>(n)) << seed;
    EXPECT_EQ(applied.size(), h.commands_sent) << seed;
    EXPECT_EQ(r.bridge->stats().commands, h.commands_sent) << seed;
    EXPECT_EQ(h.queued, 0u);
    EXPECT_FALSE(h.lost) << "seed " << seed << ": " << h.lost_why;
    EXPECT_GT(h.session.resent, 0u);
    // The steps: 6 223 forward and 4 440 back, every one made, none twice.
    EXPECT_EQ(h.extruder_steps, total);
    EXPECT_EQ(r.extruder.made, total)
        << "seed " << seed << ": " << r.extruder.made << " made of " << total << "; watchdog stops "
        << r.bridge->stats().watchdog_stops;
    replaced += h.commands_replaced;
  }
  EXPECT_GT(replaced, 0u) << "no set-point was ever replaced: this tests nothing";
}

// The same line with the host on a loaded machine: its thread now and then does not run for
// up to half a second (what arrives meanwhile is read when it does), and the print starts
// writing set-points at once, before the link is up; the set-points come irregularly, as a
// late control loop sends them. A host held up while it connects starts another attempt, and
// the bridge's answers to the one before are still on their way: taken for this session's,
// their acks acknowledged its `hello` (protocol 3; 4 of these 200 seeds then saw a bridge
// "restart" and lost 115 … 152 steps: what link_lossy showed now and then on a loaded machine).
// Every extruder step is made once, over 200 seeds, and the bridge never seems to restart.
TEST(BridgeLink, AHostThatFallsBehindLosesNoExtruderStep) {
  const Faults all = issue_line(700, 1500);  // tests/link_lossy.sh's periods
  std::uint64_t replaced = 0, hiccups = 0;
  int late = 0;  // seeds where the bridge's answers to an attempt before came late
  for (unsigned seed = 1; seed <= 200; ++seed) {
    Rig r(all, seed);
    std::mt19937 rng(seed * 31 + 5);
    r.link.configure({});
    const int n = 600;
    std::int64_t total = 0;
    for (int i = 1; i <= n; ++i) {
      drivers::MotorCommand c = numbered(i);
      c.extruder = static_cast<std::int16_t>(i % 9 == 0 ? -40 : 7);
      total += c.extruder;
      r.link.write(c);
      if (rng() % 40 == 0) {
        r.host_busy_until = r.now + 20 + static_cast<int>(rng() % 480);
        ++hiccups;
      }
      r.run(5 + static_cast<int>(rng() % 11));
    }
    r.run(3000);
    const drivers::LinkHealth h = r.link.health();
    EXPECT_FALSE(h.lost) << "seed " << seed << ": " << h.lost_why;
    EXPECT_EQ(h.extruder_steps, total) << seed;
    EXPECT_EQ(r.extruder.made, total)
        << "seed " << seed << ": " << r.extruder.made << " made of " << total << "; watchdog stops "
        << r.bridge->stats().watchdog_stops << ", bridge restarts " << h.bridge_restarts
        << ", dropped " << h.extruder_dropped;
    EXPECT_EQ(h.bridge_restarts, 0u) << seed;
    replaced += h.commands_replaced;
    // One is the bridge's announcement of its start; more, an attempt's answers heard late.
    if (h.frames_before > 1) ++late;
  }
  EXPECT_GT(replaced, 0u);
  EXPECT_GT(hiccups, 0u);
  // Measured: 13 of the 200.
  EXPECT_GE(late, 10) << "the bridge's answers to an attempt before were seldom heard late: "
                         "this tests little";
}

// A line that carries nothing at all is lost after the link's bound (3 s), and said so; one
// that stalls for 200 ms, or for a second, is not.
TEST(BridgeLink, OnlyALineThatCarriesNothingForLongIsLost) {
  for (const int stall : {200, 1000, 5000}) {
    Rig r;
    r.link.configure({});
    r.run(100);
    ASSERT_TRUE(r.link.connected());
    for (int i = 1; i <= 100; ++i) {
      r.link.write(numbered(i));
      if (i == 50) r.cut = true;
      r.run(i == 50 ? stall : 10);
      if (i == 50) r.cut = false;
      if (r.link.health().lost) break;
    }
    r.run(1500);
    const drivers::LinkHealth h = r.link.health();
    if (stall < 3000) {
      EXPECT_FALSE(h.lost) << stall << " ms: " << h.lost_why;
      EXPECT_EQ(commands_applied(r.bus).back(), 100) << stall;
    } else {
      EXPECT_TRUE(h.lost) << stall;
      EXPECT_NE(h.lost_why.find("acknowledged nothing for 3.0 s"), std::string::npos) << h.lost_why;
    }
  }
}

// The bridge's watchdog stops the extruder with the motors when set-points stop coming; the
// steps it had not made yet are made when they come again, so that a stall of the line costs
// no filament. An emergency stop drops them for good.
TEST(BridgeLink, AWatchdogStopKeepsTheExtrudersCount) {
  Rig r;
  r.link.configure({});
  r.run(100);
  drivers::MotorCommand c = numbered(1);
  c.extruder = 8000;  // 400 ms of steps at the bridge's rate
  r.link.write(c);
  r.run(20);
  r.cut = true;  // the bridge hears nothing: its watchdog stops everything after 200 ms
  r.run(400);
  ASSERT_EQ(r.bridge->stats().watchdog_stops, 1u);
  EXPECT_LT(r.extruder.made, 8000);
  EXPECT_EQ(r.extruder.due, 0) << "the watchdog did not stop the extruder";
  r.cut = false;
  for (int i = 2; i <= 40; ++i) {  // set-points again, 10 ms apart: the first brings 10 steps
    c = numbered(i);
    c.extruder = i == 2 ? 10 : 0;
    r.link.write(c);
    r.run(10);
  }
  EXPECT_EQ(r.extruder.made, 8010) << "due " << r.extruder.due;
  EXPECT_EQ(r.bridge->stats().watchdog_stops, 1u);
  EXPECT_FALSE(r.link.health().lost);
  // An emergency stop drops what is due, for good.
  c = numbered(41);
  c.extruder = 8000;
  r.link.write(c);
  r.run(50);
  r.link.emergency_stop();
  r.run(50);
  const std::int64_t at_stop = r.extruder.made;
  EXPECT_LT(at_stop, 8010 + 8000);
  r.link.configure({});
  r.run(50);
  for (int i = 42; i <= 80; ++i) {
    r.link.write(numbered(i));
    r.run(10);
  }
  EXPECT_EQ(r.extruder.made, at_stop);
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
  // the issue's 250 ms of the kill.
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
  for (int i = 1; i <= 20; ++i) {
    drivers::MotorCommand c = numbered(i);
    c.extruder = 5;
    r.link.write(c);
  }
  r.link.stop();
  // Each replaced the one before; the last one waiting is dropped, and its steps.
  EXPECT_EQ(r.link.health().commands_replaced, 19u);
  EXPECT_EQ(r.link.health().commands_dropped, 1u);
  EXPECT_EQ(r.link.health().extruder_dropped, 100);
  EXPECT_EQ(r.link.health().extruder_steps, 0);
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
