// The bridge's side of the protocol: frames from the UART in, MD25 register accesses out, and
// the answers back. The Arduino firmware runs it over its I2C bus; the simulator runs the very
// same code over the MD25 model — so what the host talks to in a test is the firmware's logic.
//
//   motor            board  speed reg  encoder (first byte)  current
//   0 left wheel       0       0            2                  11
//   1 right wheel      0       1            6                  12
//   2 revolute         1       0            2                  11
//   3 vertical screw   2       0            2                  11
//   4 horizontal       2       1            6                  12
//
// Safety: when no new speed command (a fresh sequence number, applied) has arrived for the
// configured watchdog time (200 ms by default), every motor and the extruder are set to stop
// (β = 128) and kept there until one comes — heartbeats, statuses, acks and a frame heard
// again do not feed it; the extruder's steps still due then are made when commands resume, so
// its running total stays exact across a stall. An emergency stop latches until the next
// `configure`, and drops them. Each MD25's own 2-s timeout stays on
// as the last line of defence (the bridge itself hung).
//
// No heap, no exceptions, C++14: the firmware compiles this file too.
#pragma once

#include <stdint.h>

#include "mmprint/protocol/frame_codec.hpp"
#include "mmprint/protocol/messages.hpp"
#include "mmprint/protocol/session.hpp"

namespace mmprint {
namespace protocol {

// The three boards' registers: I2C on the Arduino (address 0xB0 + 2·board, 7-bit 0x58 + b),
// the model in the simulator.
class Md25Bus {
 public:
  // Writes `n` consecutive registers from `reg` of `board` (0 … 2); false if it did not answer.
  virtual bool write(uint8_t board, uint8_t reg, const uint8_t* data, uint8_t n) = 0;
  // Reads them; false if the board did not answer.
  virtual bool read(uint8_t board, uint8_t reg, uint8_t* data, uint8_t n) = 0;

 protected:
  ~Md25Bus() = default;
};

// The print head's extruder: a stepper on the bridge's own pins (the firmware: STEP and DIR),
// the simulator's model of it.
class Extruder {
 public:
  // `steps` more to make (the sign the direction), spread over `period_ms` together with
  // those not made yet.
  virtual void add_steps(int16_t steps, uint16_t period_ms) = 0;
  // Stops at once; returns the steps that were due and not made (signed).
  virtual int16_t stop() = 0;

 protected:
  ~Extruder() = default;
};

// The bridge firmware's version (firmware/), which the simulated bridge reports too: 0.9 is the
// first to speak protocol 4.
constexpr uint8_t kFirmwareVersion[3] = {0, 9, 0};

struct BridgeSetup {
  uint8_t firmware[3] = {0, 0, 0};  // major, minor, patch
  uint16_t watchdog_ms = 200;       // [ms] until `configure` sets another
};

struct BridgeStats {
  uint32_t commands = 0;        // set_beta applied
  uint32_t messages = 0;        // data messages carried out (all kinds)
  uint32_t watchdog_stops = 0;  // times the link watchdog stopped the motors
  uint32_t bus_errors = 0;      // register accesses a board did not answer
  uint32_t refused = 0;         // messages answered by `error`
};

class BridgeCore {
 public:
  // `extruder` may be null: a bridge without a print head ignores the extruder's steps.
  BridgeCore(Md25Bus& bus, const BridgeSetup& setup, Extruder* extruder = nullptr);

  // At power-on: finds the boards, stops every motor, and announces itself to the host with a
  // reset frame. `reset_flags`: kResetPowerOn and/or kResetWatchdog.
  void start(uint32_t now_ms, uint16_t reset_flags);
  // One byte from the UART.
  void receive(uint8_t byte, uint32_t now_ms);
  // The next frame to send into `out` (room for kMaxFrame bytes); its size, 0 if none is due.
  // Call until it returns 0 while the UART has room.
  uint8_t transmit(uint8_t* out, uint32_t now_ms);
  // The watchdog's check: call often (every millisecond or so).
  void tick(uint32_t now_ms);

  const BridgeStats& stats() const { return stats_; }
  const Session& session() const { return session_; }
  const FrameDecoder& decoder() const { return decoder_; }
  bool stopped_by_watchdog() const { return watchdog_tripped_; }
  bool emergency_stopped() const { return estop_; }
  uint16_t watchdog_ms() const { return watchdog_ms_; }

 private:
  void handle(const Frame& frame, uint32_t now_ms);
  void apply(const SetBeta& m, uint32_t now_ms);
  void stop_all();
  // The extruder's count to zero (a new session, `configure`, `reset_encoders`): what it owed
  // is forgotten, the next total counts from 0.
  void zero_extruder();
  bool reply(const uint8_t* payload, uint8_t length);
  void refuse(ErrorCode code, uint8_t about, uint8_t detail);
  void probe();

  Md25Bus& bus_;
  Extruder* extruder_;
  // The command period as it arrives [ms, ×16]: what the extruder's steps are spread over.
  uint16_t period_x16_ = 10 * 16;
  uint32_t last_command_ = 0;
  bool commanded_ = false;
  uint16_t extruder_total_ = 0;  // [steps, mod 65 536] the last total applied
  int16_t extruder_owed_ = 0;    // [steps] due when the watchdog stopped it: made on resuming
  BridgeSetup setup_;
  Session session_;
  FrameDecoder decoder_;
  uint16_t watchdog_ms_;
  uint32_t last_good_ = 0;         // [ms] the last new speed command applied
  bool watchdog_tripped_ = false;  // the watchdog has stopped the motors; no command since
  bool watchdog_event_ = false;    // … while they ran, not yet reported in `status`
  bool moving_ = false;            // a speed other than stop was applied since the last stop
  bool estop_ = false;
  uint8_t mode_ = 0;  // the boards' mode, as configured (0: 128 stops, 1: 0 stops)
  uint16_t reset_flags_ = 0;
  uint8_t boards_found_ = 0;
  bool announce_ = false;
  // The number of the host's latest reset, to send back in a reset of ours (0: none due).
  uint8_t answer_reset_ = 0;
  // The newest encoder reading, to go as a datagram (a newer one replaces it).
  uint8_t telemetry_[kMaxPayload];
  uint8_t telemetry_length_ = 0;
  // Answers waiting for room in the window (identify, status, error): a small queue.
  static constexpr uint8_t kReplies = 4;
  uint8_t replies_[kReplies][kMaxPayload];
  uint8_t reply_length_[kReplies];
  uint8_t reply_head_ = 0, reply_count_ = 0;
  uint16_t applied_ = 0;  // set_beta applied this session (mod 65 536)
  BridgeStats stats_;
};

}  // namespace protocol
}  // namespace mmprint
