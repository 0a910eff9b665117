// The bridge firmware's own image (build/firmware/bridge_atmega328p.elf) in the emulated AVR,
// its TWI carrying the simulated robot's three MD25 boards, talked to by the host's BridgeLink
// byte for byte: the handshake, every command on the boards' registers, the encoders back,
// the link watchdog's stop, a reset, and the firmware's timing.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "mmprint/avr/firmware_bridge.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/sim/bridge_sim.hpp"

namespace {

using namespace mmprint;

const std::string kElf = MMPRINT_FIRMWARE_ELF;

Config quiet_config() {
  Config c = default_config();
  c.sim.link.latency = 0;
  return c;
}

// The host's link and the emulated bridge, a millisecond at a time. The bridge takes the
// host's bytes into its UART at the line's pace (115200 baud), as a serial port's buffer would.
template <class Bridge = avr::FirmwareBridge>
struct Rig {
  explicit Rig(const Config& c = quiet_config()) : bridge(make(c)) {}
  static Bridge make(const Config& c) {
    if constexpr (std::is_same_v<Bridge, avr::FirmwareBridge>)
      return Bridge(c, kElf);
    else
      return Bridge(c);
  }
  void step() {
    if (host_alive) {
      std::uint8_t out[256];
      const std::size_t n = link.output(out, sizeof out, now);
      if (n > 0) bridge.receive(out, n);
    }
    const std::vector<std::uint8_t> in = bridge.advance(1);
    if (host_alive && !in.empty()) link.on_bytes(in.data(), in.size(), now);
    ++now;
  }
  void run(int ms) {
    for (int i = 0; i < ms; ++i) step();
  }
  // The host's handshake and the boards' settings; true once the bridge has answered.
  bool connect(int ms = 300) {
    link.configure({});
    run(ms);
    return link.connected();
  }
  // `n` commands, one every `every_ms`.
  void drive(const drivers::MotorCommand& c, int n, int every_ms) {
    for (int i = 0; i < n; ++i) {
      link.write(c);
      run(every_ms);
    }
  }
  int target(int board, int motor) const { return bridge.robot().board(board).target_speed(motor); }
  bool all_stopped() const {
    return target(0, 0) == 0 && target(0, 1) == 0 && target(1, 0) == 0 && target(2, 0) == 0 &&
           target(2, 1) == 0;
  }
  Bridge bridge;
  drivers::BridgeLink link;
  std::uint32_t now = 0;
  bool host_alive = true;
};

drivers::MotorCommand command(std::array<std::uint8_t, 5> b) {
  drivers::MotorCommand c;
  for (std::size_t i = 0; i < 5; ++i) c.beta[i] = b[i];
  return c;
}

TEST(FirmwareBridge, AnswersTheHandshakeWithItsVersionAndAllThreeBoards) {
  Rig<> r;
  r.link.configure({});
  r.run(300);
  const drivers::LinkHealth h = r.link.health();
  ASSERT_TRUE(h.connected) << r.bridge.last_log();
  ASSERT_TRUE(h.bridge.has_value());
  EXPECT_EQ(h.bridge->firmware[0], 0);
  EXPECT_EQ(h.bridge->firmware[1], 9);  // 0.9: protocol 4
  EXPECT_EQ(h.bridge->boards_found, 0b111) << "all three MD25s answer on the emulated bus";
  EXPECT_EQ(h.bridge->watchdog_ms, 200);
  ASSERT_TRUE(h.status.has_value());
  // The boards' battery register (12.x V) read over I2C by the firmware.
  EXPECT_GT(h.status->battery_dv[0], 110);
  EXPECT_LT(h.status->battery_dv[0], 130);
  EXPECT_EQ(r.bridge.figures().mcu, "atmega328p");
}

TEST(FirmwareBridge, EveryCommandReachesTheRegistersAndTheEncodersComeBack) {
  Rig<> r;
  ASSERT_TRUE(r.connect());
  // 100 Hz for 3 s, each command once.
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    r.link.write(command({200, 60, 140, 128, 100}));
    r.run(10);
  }
  // The bytes as the firmware wrote them to the boards (mode 0: offset binary).
  EXPECT_EQ(r.target(0, 0), 72);
  EXPECT_EQ(r.target(0, 1), -68);
  EXPECT_EQ(r.target(1, 0), 12);
  EXPECT_EQ(r.target(2, 0), 0);
  EXPECT_EQ(r.target(2, 1), -28);
  r.link.write(command({128, 128, 128, 128, 128}));
  r.run(1500);                                       // stopped, settled (the MD25s ramp down)
  r.link.write(command({128, 128, 128, 128, 128}));  // one more: encoders of the robot at rest
  r.run(50);
  const drivers::LinkHealth h = r.link.health();
  EXPECT_EQ(h.commands_sent, static_cast<std::uint64_t>(n + 2));
  EXPECT_EQ(h.commands_applied, h.commands_sent) << "each applied once, none lost";
  EXPECT_EQ(h.session.resent, 0u) << "a clean line needs no retransmission";
  EXPECT_EQ(r.bridge.figures().commands, h.commands_sent);
  drivers::Telemetry t;
  ASSERT_TRUE(r.link.read(t));
  // The host's unwrapped counts equal the boards' 32-bit counters (they moved thousands).
  const int where[5][2] = {{0, 0}, {0, 1}, {1, 0}, {2, 0}, {2, 1}};
  for (int i = 0; i < 5; ++i) {
    const std::int32_t truth = r.bridge.robot().board(where[i][0]).encoder(where[i][1]);
    EXPECT_EQ(t.encoders[static_cast<std::size_t>(i)], truth) << "motor " << i;
  }
  EXPECT_GT(std::abs(r.bridge.robot().board(0).encoder(0)), 1000);
}

TEST(FirmwareBridge, ItsWatchdogStopsEveryMotorWhenTheHostFallsSilent) {
  Rig<> r;
  ASSERT_TRUE(r.connect());
  r.drive(command({180, 180, 150, 150, 150}), 50, 10);
  ASSERT_FALSE(r.all_stopped());
  r.host_alive = false;  // SIGKILL: not a byte more
  const std::uint32_t silent_at = r.now;
  int stopped_after = -1;
  for (int ms = 0; ms < 1000 && stopped_after < 0; ++ms) {
    r.step();
    if (r.all_stopped()) stopped_after = ms;
  }
  // 200 ms after the last good frame (which was the last command, ≤ 10 ms before), within
  // the 250 ms; and not before the watchdog's time.
  ASSERT_GE(stopped_after, 0) << "the motors never stopped";
  EXPECT_LE(stopped_after, 250) << "after the host fell silent at " << silent_at << " ms";
  EXPECT_GE(stopped_after, 180);
}

TEST(FirmwareBridge, AResetStopsTheMotorsAndTheHostNoticesIt) {
  Rig<> r;
  ASSERT_TRUE(r.connect());
  r.drive(command({180, 180, 150, 150, 150}), 30, 10);
  ASSERT_FALSE(r.all_stopped());
  r.bridge.reset();
  r.run(5);
  EXPECT_TRUE(r.all_stopped()) << "the firmware stops every motor as it starts";
  r.run(500);
  EXPECT_EQ(r.link.health().bridge_restarts, 1u);
  EXPECT_EQ(r.bridge.figures().resets, 1u);
}

TEST(FirmwareBridge, KeepsUpWithTheControlRate) {
  // 200 Hz, the faster of the two rates: every command sent is applied, and each answer leaves the
  // bridge before the next command is in (the host gets it later: the line's byte time).
  Rig<> r;
  ASSERT_TRUE(r.connect());
  r.drive(command({140, 140, 128, 128, 128}), 400, 5);
  r.run(100);
  const avr::FirmwareFigures& f = r.bridge.figures();
  const drivers::LinkHealth h = r.link.health();
  EXPECT_EQ(h.commands_applied, h.commands_sent);
  // A set-point replaced by the next while it waited for the window: 2 of 400, measured — the
  // status poll each second keeps the AVR a few milliseconds, and the one that waited that
  // long is obsolete.
  EXPECT_LE(h.commands_replaced, 2u);
  EXPECT_FALSE(h.lost);
  // Per command: two-byte speed writes to boards 0 and 2, one byte to board 1 (10 bytes with
  // addresses and register numbers), the counters read back (8 + 4 + 8 bytes, 29 with the
  // addressing): 39 bytes, a little more with the status polls.
  const double bytes = double(f.bus_bytes) / double(f.commands);
  EXPECT_GT(bytes, 39.0);
  EXPECT_LT(bytes, 42.0);
  // The 100-kHz bus alone takes 39 × 9 × 10 µs = 3.5 ms of the 5.
  EXPECT_GT(f.turnaround(0.5), 3500.0);
  EXPECT_LT(f.turnaround(0.5), 5000.0);
  EXPECT_LT(f.load(), 0.9);
}

TEST(FirmwareBridge, SurvivesGarbageAndThenServesTheHost) {
  Rig<> r;
  r.host_alive = false;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  // 20 000 random bytes: as fast as the line carries them (11.5 a millisecond).
  for (int ms = 0; ms < 1800; ++ms) {
    std::uint8_t junk[11];
    for (std::uint8_t& b : junk) b = static_cast<std::uint8_t>(byte(rng));
    r.bridge.receive(junk, sizeof junk);
    r.bridge.advance(1);
  }
  EXPECT_TRUE(r.all_stopped()) << "garbage moved a motor";
  EXPECT_EQ(r.bridge.figures().resets, 0u) << "the firmware restarted (its watchdog?)";
  r.host_alive = true;
  ASSERT_TRUE(r.connect(500));
  r.link.write(command({140, 140, 128, 128, 128}));
  r.run(50);
  EXPECT_EQ(r.target(0, 0), 12);
}

// The extruder: 9 steps a command for 100 commands, then −5 for 100, the commands' spacing
// uneven (7, 13, 10 ms …); then more steps than 200 ms can make, and the host falls silent:
// the watchdog must stop the extruder too. Returns the steps made in each part and after the
// watchdog's stop.
struct Extrusion {
  std::int64_t forward = 0, back = 0, burst = 0, after = 0;
};
template <class Bridge>
Extrusion extrude(Rig<Bridge>& r) {
  Extrusion x;
  EXPECT_TRUE(r.connect());
  const int spacing[3] = {7, 13, 10};
  const auto part = [&](std::int16_t steps, int n) {
    const std::int64_t s0 = r.bridge.extruder_steps();
    drivers::MotorCommand c;
    for (int i = 0; i < n; ++i) {
      c.extruder = steps;
      r.link.write(c);
      r.run(spacing[i % 3]);
    }
    c.extruder = 0;
    r.link.write(c);
    r.run(50);  // what was still due is made
    return r.bridge.extruder_steps() - s0;
  };
  x.forward = part(9, 100);
  x.back = part(-5, 100);
  const std::int64_t s0 = r.bridge.extruder_steps();
  drivers::MotorCommand c;
  c.extruder = 30000;  // 1.5 s at the bridge's 20 000 steps/s
  r.link.write(c);
  r.run(5);
  r.host_alive = false;
  r.run(400);
  x.burst = r.bridge.extruder_steps() - s0;
  const std::int64_t s1 = r.bridge.extruder_steps();
  r.run(1000);
  x.after = r.bridge.extruder_steps() - s1;
  return x;
}

TEST(FirmwareBridge, MakesEveryExtruderStepOnceWhateverTheTimingAndStopsWithTheMotors) {
  Rig<> r;
  const Extrusion x = extrude(r);
  // Counted on the STEP pin with DIR: exactly what was commanded, though the commands came
  // 7, 13 and 10 ms apart.
  EXPECT_EQ(x.forward, 900);
  EXPECT_EQ(x.back, -500);
  // The burst: stepped at the bridge's top rate until the watchdog (200 ms after the last
  // good frame) stopped it — about 20 000 × 0.2 s — then not one step more.
  EXPECT_GT(x.burst, 3000);
  EXPECT_LT(x.burst, 5500);
  EXPECT_EQ(x.after, 0) << "the link watchdog left the extruder running";
  // The compiled-in bridge steps the same way.
  Rig<sim::BridgeSim> s;
  const Extrusion y = extrude(s);
  EXPECT_EQ(y.forward, 900);
  EXPECT_EQ(y.back, -500);
  EXPECT_NEAR(static_cast<double>(y.burst), static_cast<double>(x.burst), 300.0);
  EXPECT_EQ(y.after, 0);
}

TEST(FirmwareBridge, ABadImageIsNamed) {
  const Config c = quiet_config();
  try {
    avr::FirmwareBridge b(c, "/nonexistent/bridge.elf");
    FAIL() << "loaded a missing file";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/bridge.elf"), std::string::npos);
  }
  try {
    avr::FirmwareBridge b(c, "/bin/sh");  // an ELF, for x86-64
    FAIL() << "loaded a host program";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("not an AVR image"), std::string::npos) << e.what();
  }
}

}  // namespace
