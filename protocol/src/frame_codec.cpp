#include "mmprint/protocol/frame_codec.hpp"

#include "mmprint/protocol/crc16.hpp"

namespace mmprint {
namespace protocol {

namespace {

constexpr uint8_t kMaxEncoded = kMaxFrame - 1;  // COBS bytes before the 0x00

bool known_kind(uint8_t ctrl) {
  const uint8_t kind = ctrl >> 5;
  return kind >= static_cast<uint8_t>(FrameKind::data) &&
         kind <= static_cast<uint8_t>(FrameKind::reset);
}

}  // namespace

size_t encode_frame(const Frame& f, uint8_t* out) {
  if (f.length > kMaxPayload) return 0;
  uint8_t raw[kFrameRaw + kMaxPayload];
  raw[0] = static_cast<uint8_t>((static_cast<uint8_t>(f.kind) << 5) | f.length);
  raw[1] = f.kind == FrameKind::data || f.kind == FrameKind::reset ? f.seq : 0;
  raw[2] = f.ack;
  for (uint8_t i = 0; i < f.length; ++i) raw[kFrameHeader + i] = f.payload[i];
  const size_t n = kFrameHeader + f.length;
  const uint16_t crc = crc16(raw, n);
  raw[n] = static_cast<uint8_t>(crc >> 8);
  raw[n + 1] = static_cast<uint8_t>(crc & 0xFF);

  // COBS: each run of non-zero bytes is preceded by its length + 1; a zero becomes the end
  // of a run. (Runs of 254 need the 0xFF code; frames are shorter than that.)
  size_t code_at = 0, o = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < n + 2; ++i) {
    if (raw[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = raw[i];
      ++code;
    }
  }
  out[code_at] = code;
  out[o++] = 0x00;
  return o;
}

bool FrameDecoder::push(uint8_t byte) {
  if (byte != 0x00) {
    if (used_ < kMaxEncoded) {
      buffer_[used_++] = byte;
    } else if (!overlong_) {
      overlong_ = true;  // counted once, when the 0x00 ends it
    }
    return false;
  }
  const bool good = finish();
  used_ = 0;
  overlong_ = false;
  return good;
}

bool FrameDecoder::finish() {
  if (overlong_) {
    ++counters_.overlong;
    return false;
  }
  if (used_ == 0) return false;  // two 0x00 in a row: an idle line, or a flush
  // COBS decoding.
  uint8_t raw[kMaxEncoded];
  uint8_t o = 0;
  for (uint8_t i = 0; i < used_;) {
    const uint8_t code = buffer_[i++];
    if (i + code - 1 > used_) {
      ++counters_.malformed;
      return false;
    }
    for (uint8_t k = 1; k < code; ++k) raw[o++] = buffer_[i++];
    if (code != 0xFF && i < used_) raw[o++] = 0;
  }
  // The length in ctrl must be the length that came: a CRC alone does not see a lost 0x00 at
  // the end of a frame whose CRC register stood at 0 there (a zero register stays zero).
  if (o < kFrameRaw || o - kFrameRaw > kMaxPayload || !known_kind(raw[0]) ||
      (raw[0] & 0x1F) != o - kFrameRaw) {
    ++counters_.malformed;
    return false;
  }
  const uint16_t crc = static_cast<uint16_t>((raw[o - 2] << 8) | raw[o - 1]);
  if (crc16(raw, o - 2u) != crc) {
    ++counters_.bad_crc;
    return false;
  }
  const FrameKind kind = static_cast<FrameKind>(raw[0] >> 5);
  const uint8_t length = static_cast<uint8_t>(o - kFrameRaw);
  // Only data and datagrams carry a payload; only data a sequence number, and a reset its
  // session's number.
  if ((kind != FrameKind::data && kind != FrameKind::datagram && length != 0) ||
      (kind != FrameKind::data && kind != FrameKind::reset && raw[1] != 0)) {
    ++counters_.malformed;
    return false;
  }
  frame_.kind = kind;
  frame_.seq = raw[1];
  frame_.ack = raw[2];
  frame_.length = length;
  for (uint8_t i = 0; i < length; ++i) frame_.payload[i] = raw[kFrameHeader + i];
  ++counters_.frames;
  return true;
}

}  // namespace protocol
}  // namespace mmprint
