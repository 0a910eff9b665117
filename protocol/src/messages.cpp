#include "mmprint/protocol/messages.hpp"

namespace mmprint {
namespace protocol {

namespace {

// Little-endian fields into a payload.
struct Writer {
  uint8_t* out;
  size_t n;
  explicit Writer(uint8_t* o, MessageId id) : out(o), n(0) { u8(static_cast<uint8_t>(id)); }
  void u8(uint8_t v) { out[n++] = v; }
  void u16(uint16_t v) {
    u8(static_cast<uint8_t>(v & 0xFF));
    u8(static_cast<uint8_t>(v >> 8));
  }
  void u32(uint32_t v) {
    u16(static_cast<uint16_t>(v & 0xFFFF));
    u16(static_cast<uint16_t>(v >> 16));
  }
};

// … and out of one: `ok` only if the id and the size are this message's.
struct Reader {
  const uint8_t* p;
  size_t at;
  bool ok;
  Reader(const uint8_t* data, size_t n, MessageId id, size_t size)
      : p(data), at(1), ok(n == size && n > 0 && data[0] == static_cast<uint8_t>(id)) {}
  uint8_t u8() { return p[at++]; }
  uint16_t u16() {
    const uint16_t lo = u8();
    return static_cast<uint16_t>(lo | (static_cast<uint16_t>(u8()) << 8));
  }
  uint32_t u32() {
    const uint32_t lo = u16();
    return lo | (static_cast<uint32_t>(u16()) << 16);
  }
};

}  // namespace

// Sizes, id included.
constexpr size_t kHelloSize = 2, kIdentifySize = 8, kSetBetaSize = 1 + kBridgeMotors + 2,
                 kSetBetaMotorsOnly = 1 + kBridgeMotors, kConfigureSize = 6,
                 kEncodersSize = 5 + 2 * kBridgeMotors,
                 kStatusSize = 1 + kBoards + kBridgeMotors + 8, kErrorSize = 4;

size_t encode(const Hello& m, uint8_t* out) {
  Writer w(out, MessageId::hello);
  w.u8(m.protocol_version);
  return w.n;
}
bool decode(const uint8_t* p, size_t n, Hello& m) {
  Reader r(p, n, MessageId::hello, kHelloSize);
  if (!r.ok) return false;
  m.protocol_version = r.u8();
  return true;
}

size_t encode(const Identify& m, uint8_t* out) {
  Writer w(out, MessageId::identify);
  w.u8(m.protocol_version);
  for (int i = 0; i < 3; ++i) w.u8(m.firmware[i]);
  w.u8(m.boards_found);
  w.u16(m.watchdog_ms);
  return w.n;
}
bool decode(const uint8_t* p, size_t n, Identify& m) {
  Reader r(p, n, MessageId::identify, kIdentifySize);
  if (!r.ok) return false;
  m.protocol_version = r.u8();
  for (int i = 0; i < 3; ++i) m.firmware[i] = r.u8();
  m.boards_found = r.u8();
  m.watchdog_ms = r.u16();
  return m.boards_found < (1u << kBoards);
}

size_t encode(const SetBeta& m, uint8_t* out) {
  Writer w(out, MessageId::set_beta);
  for (int i = 0; i < kBridgeMotors; ++i) w.u8(m.beta[i]);
  if (m.has_extruder) w.u16(m.extruder);
  return w.n;
}
bool decode(const uint8_t* p, size_t n, SetBeta& m) {
  // The five bytes alone (a host without a print head) or with the extruder's steps.
  Reader r(p, n, MessageId::set_beta, n == kSetBetaMotorsOnly ? kSetBetaMotorsOnly : kSetBetaSize);
  if (!r.ok) return false;
  for (int i = 0; i < kBridgeMotors; ++i) m.beta[i] = r.u8();
  m.has_extruder = n == kSetBetaSize;
  m.extruder = m.has_extruder ? r.u16() : 0;
  return true;
}

size_t encode(const Configure& m, uint8_t* out) {
  Writer w(out, MessageId::configure);
  w.u8(m.mode);
  w.u8(m.acceleration);
  w.u8(static_cast<uint8_t>((m.regulation ? 1 : 0) | (m.md25_timeout ? 2 : 0)));
  w.u16(m.watchdog_ms);
  return w.n;
}
bool decode(const uint8_t* p, size_t n, Configure& m) {
  Reader r(p, n, MessageId::configure, kConfigureSize);
  if (!r.ok) return false;
  m.mode = r.u8();
  m.acceleration = r.u8();
  const uint8_t flags = r.u8();
  m.regulation = (flags & 1) != 0;
  m.md25_timeout = (flags & 2) != 0;
  m.watchdog_ms = r.u16();
  return m.mode <= 1 && m.acceleration >= 1 && m.acceleration <= 10 && (flags & ~3u) == 0 &&
         m.watchdog_ms >= 20 && m.watchdog_ms <= 5000;
}

size_t encode(const Encoders& m, uint8_t* out) {
  Writer w(out, MessageId::encoders);
  w.u16(m.time_ms);
  w.u16(m.applied);
  for (int i = 0; i < kBridgeMotors; ++i) w.u16(static_cast<uint16_t>(m.counts[i]));
  return w.n;
}
bool decode(const uint8_t* p, size_t n, Encoders& m) {
  Reader r(p, n, MessageId::encoders, kEncodersSize);
  if (!r.ok) return false;
  m.time_ms = r.u16();
  m.applied = r.u16();
  for (int i = 0; i < kBridgeMotors; ++i) m.counts[i] = static_cast<int16_t>(r.u16());
  return true;
}

size_t encode(const Status& m, uint8_t* out) {
  Writer w(out, MessageId::status);
  for (int i = 0; i < kBoards; ++i) w.u8(m.battery_dv[i]);
  for (int i = 0; i < kBridgeMotors; ++i) w.u8(m.current_da[i]);
  w.u16(m.flags);
  w.u16(m.bad_frames);
  w.u32(m.commands);
  return w.n;
}
bool decode(const uint8_t* p, size_t n, Status& m) {
  Reader r(p, n, MessageId::status, kStatusSize);
  if (!r.ok) return false;
  for (int i = 0; i < kBoards; ++i) m.battery_dv[i] = r.u8();
  for (int i = 0; i < kBridgeMotors; ++i) m.current_da[i] = r.u8();
  m.flags = r.u16();
  m.bad_frames = r.u16();
  m.commands = r.u32();
  return (m.flags & ~0x7Fu) == 0;
}

size_t encode(const Error& m, uint8_t* out) {
  Writer w(out, MessageId::error);
  w.u8(static_cast<uint8_t>(m.code));
  w.u8(m.about);
  w.u8(m.detail);
  return w.n;
}
bool decode(const uint8_t* p, size_t n, Error& m) {
  Reader r(p, n, MessageId::error, kErrorSize);
  if (!r.ok) return false;
  const uint8_t code = r.u8();
  m.code = static_cast<ErrorCode>(code);
  m.about = r.u8();
  m.detail = r.u8();
  return code >= 1 && code <= 5;
}

// The messages with nothing but their id.
size_t encode(const ResetEncoders&, uint8_t* out) {
  return Writer(out, MessageId::reset_encoders).n;
}
size_t encode(const GetStatus&, uint8_t* out) { return Writer(out, MessageId::get_status).n; }
size_t encode(const EmergencyStop&, uint8_t* out) {
  return Writer(out, MessageId::emergency_stop).n;
}
size_t encode(const Heartbeat&, uint8_t* out) { return Writer(out, MessageId::heartbeat).n; }
bool decode(const uint8_t* p, size_t n, ResetEncoders&) {
  return Reader(p, n, MessageId::reset_encoders, 1).ok;
}
bool decode(const uint8_t* p, size_t n, GetStatus&) {
  return Reader(p, n, MessageId::get_status, 1).ok;
}
bool decode(const uint8_t* p, size_t n, EmergencyStop&) {
  return Reader(p, n, MessageId::emergency_stop, 1).ok;
}
bool decode(const uint8_t* p, size_t n, Heartbeat&) {
  return Reader(p, n, MessageId::heartbeat, 1).ok;
}

}  // namespace protocol
}  // namespace mmprint
