// The messages inside the frames' payloads (frame_codec.hpp): a message id, then its fields,
// little-endian, fixed size per message. docs/protocol.md draws each one.
//
// Host → bridge travels in data frames (each applied exactly once, in order); the bridge's
// telemetry (`encoders`) in datagrams (the newest copy is all that matters); its answers
// (`identify`, `status`, `error`) in data frames.
//
// encode() writes a message and returns its size (at most kMaxPayload); decode() reads one
// and returns false unless the bytes are exactly that message (id, size, values in range).
// No heap, no exceptions, C++14: the firmware compiles this file too.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace mmprint {
namespace protocol {

constexpr uint8_t kProtocolVersion = 4;
constexpr uint8_t kBridgeMotors = 5;  // left wheel, right wheel, revolute, vertical, horizontal
constexpr uint8_t kBoards = 3;        // MD25: wheels; revolute; the two leadscrews

enum class MessageId : uint8_t {
  // host → bridge
  hello = 0x01,           // start of a session: the host's protocol version
  set_beta = 0x10,        // the five speed bytes and the extruder's steps; answered by `encoders`
  reset_encoders = 0x11,  // all encoder counters to 0
  configure = 0x12,       // MD25 mode, acceleration, regulation, timeout; the bridge's watchdog
  get_status = 0x13,      // answered by `status`
  emergency_stop = 0x14,  // all motors to 128 and latched until the next `configure`
  heartbeat = 0x15,       // nothing to do: keeps the watchdog fed while the host waits
  // 0x20 … 0x2F are kept for the print head (heater targets, fans); its extruder's steps ride
  // in set_beta, so that motion and extrusion change in the same instant.
  // bridge → host
  identify = 0x81,  // answer to `hello`
  encoders = 0x90,  // the counters after a `set_beta` was applied
  status = 0x91,    // answer to `get_status`
  error = 0xE0,     // a message could not be carried out
};

// The id of the message in `p` (0 if empty).
inline uint8_t message_id(const uint8_t* p, size_t n) { return n > 0 ? p[0] : 0; }

struct Hello {
  uint8_t protocol_version = kProtocolVersion;
};

struct Identify {
  uint8_t protocol_version = kProtocolVersion;
  uint8_t firmware[3] = {0, 0, 0};  // major, minor, patch
  uint8_t boards_found = 0;         // bit b: MD25 number b answered on the bus
  uint16_t watchdog_ms = 0;         // [ms] the bridge's link watchdog
};

// The print head's extruder: a stepper driver's STEP and DIR on the bridge. Each set_beta
// gives where the extruder is to be: the running total of the steps the host has asked for
// since the count was zeroed (by `reset_encoders`, `configure` or a new session), mod 65 536.
// The bridge makes the difference from the last total it applied, spread evenly over the
// command period it measures, at most this fast, and carries what is not made yet into the
// next. A set_beta replaced on the host by a newer one, or sent twice, so neither loses a step
// nor makes one twice: the newest total is all that counts. Two totals the bridge applies may
// differ by at most 32 767 steps (the host stops the print before they would).
constexpr int16_t kMaxExtruderRate = 20000;  // [steps/s] the bridge's tick

struct SetBeta {
  uint8_t beta[kBridgeMotors] = {128, 128, 128, 128, 128};  // MD25 mode 0/1 bytes
  uint16_t extruder = 0;     // [steps, mod 65 536] the extruder's running total; > 0 pushes
  bool has_extruder = true;  // false: the five bytes alone (a host without a print head)
};

struct ResetEncoders {};
struct GetStatus {};
struct EmergencyStop {};
struct Heartbeat {};

struct Configure {
  uint8_t mode = 0;            // MD25 register 15: 0 or 1 (each motor its own byte)
  uint8_t acceleration = 10;   // MD25 register 14: 1 … 10
  bool regulation = true;      // MD25 speed regulation (commands 0x30/0x31)
  bool md25_timeout = true;    // MD25's own 2-s stop (commands 0x32/0x33)
  uint16_t watchdog_ms = 200;  // [ms] the bridge stops every motor after this long without a
                               // good frame: 20 … 5000
};

struct Encoders {
  uint16_t time_ms = 0;  // [ms] the bridge's clock (mod 65 536) when it read the counters
  uint16_t applied = 0;  // `set_beta` messages applied since the session began (mod 65 536)
  int16_t counts[kBridgeMotors] = {0, 0, 0, 0, 0};  // each counter's low 16 bits
};

// Error flags of `status`.
enum StatusFlag : uint16_t {
  kBoardMissing0 = 1u << 0,  // … 1 << 2: an MD25 did not answer on the bus
  kWatchdogStop = 1u << 3,   // the link watchdog stopped the motors (since the last status)
  kEmergencyStop = 1u << 4,  // latched by `emergency_stop`
  kResetPowerOn = 1u << 5,   // the bridge started since the last status: power-on or brown-out
  kResetWatchdog = 1u << 6,  // … by its hardware watchdog
};

struct Status {
  uint8_t battery_dv[kBoards] = {0, 0, 0};              // [0.1 V] each board's register 10
  uint8_t current_da[kBridgeMotors] = {0, 0, 0, 0, 0};  // [0.1 A] registers 11, 12
  uint16_t flags = 0;                                   // StatusFlag bits
  uint16_t bad_frames = 0;                              // frames dropped (CRC, malformed)
  uint32_t commands = 0;                                // data frames applied, this session
};

enum class ErrorCode : uint8_t {
  unknown_message = 1,  // an id the bridge does not know
  bad_message = 2,      // the size or a value is wrong for its id
  bus_error = 3,        // an MD25 did not answer (detail: the board)
  stopped = 4,          // refused: the emergency stop is latched
  version = 5,          // `hello` with another protocol version (detail: the bridge's)
};

struct Error {
  ErrorCode code = ErrorCode::unknown_message;
  uint8_t about = 0;   // the message id it concerns
  uint8_t detail = 0;  // the board, the version …
};

size_t encode(const Hello& m, uint8_t* out);
size_t encode(const Identify& m, uint8_t* out);
size_t encode(const SetBeta& m, uint8_t* out);
size_t encode(const ResetEncoders& m, uint8_t* out);
size_t encode(const Configure& m, uint8_t* out);
size_t encode(const GetStatus& m, uint8_t* out);
size_t encode(const EmergencyStop& m, uint8_t* out);
size_t encode(const Heartbeat& m, uint8_t* out);
size_t encode(const Encoders& m, uint8_t* out);
size_t encode(const Status& m, uint8_t* out);
size_t encode(const Error& m, uint8_t* out);

bool decode(const uint8_t* p, size_t n, Hello& m);
bool decode(const uint8_t* p, size_t n, Identify& m);
bool decode(const uint8_t* p, size_t n, SetBeta& m);
bool decode(const uint8_t* p, size_t n, ResetEncoders& m);
bool decode(const uint8_t* p, size_t n, Configure& m);
bool decode(const uint8_t* p, size_t n, GetStatus& m);
bool decode(const uint8_t* p, size_t n, EmergencyStop& m);
bool decode(const uint8_t* p, size_t n, Heartbeat& m);
bool decode(const uint8_t* p, size_t n, Encoders& m);
bool decode(const uint8_t* p, size_t n, Status& m);
bool decode(const uint8_t* p, size_t n, Error& m);

}  // namespace protocol
}  // namespace mmprint
