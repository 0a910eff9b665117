// The link's frames: what goes over the serial line between host and bridge, both ways
// (docs/protocol.md draws them byte by byte).
//
//   frame on the wire:  COBS( ctrl | seq | ack | payload (0..31) | crc_hi | crc_lo )  0x00
//
// - ctrl: the frame's kind (data, datagram, ack, nak, reset) in the high 3 bits, the payload's
//   length (0 … 31) in the low 5: a frame that lost or gained a byte is refused even where
//   its CRC happens to hold (a lost trailing 0x00 after a CRC register at 0).
// - seq: a data frame's sequence number (mod 256); 0 in the other kinds.
// - ack: the next data sequence number the sender expects from its peer (cumulative: every
//   data frame before it has arrived). Every frame carries it.
// - crc: CRC-16/CCITT-FALSE (crc16.hpp) of ctrl … payload, big-endian.
// - COBS (Cheshire & Baker, 1999) removes every zero byte from the frame at a cost of one
//   byte (frames are far below 254 bytes), so 0x00 marks the end of a frame and nothing else:
//   after line noise, a lost byte or a reset, the receiver is in step again at the next
//   0x00, without scanning a frame's bytes twice.
//
// No heap, no exceptions, C++14: the firmware compiles this file too.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace mmprint {
namespace protocol {

enum class FrameKind : uint8_t {
  data = 1,      // a message that must arrive once: sequenced, acknowledged, retransmitted
  datagram = 2,  // a message whose newest copy is all that matters (telemetry): not resent
  ack = 3,       // nothing but `ack`
  nak = 4,       // `ack` and: frame `ack` is missing, resend from there
  reset = 5,     // the sender starts its sequence numbers over (after a connect or a reset)
};

constexpr uint8_t kMaxPayload = 31;                // [bytes] (5 bits of ctrl)
constexpr uint8_t kFrameHeader = 3;                // ctrl, seq, ack
constexpr uint8_t kFrameRaw = kFrameHeader + 2;    // … and the CRC: a frame with no payload
constexpr uint8_t kFrameOverhead = kFrameRaw + 2;  // … and COBS' byte and the 0x00
constexpr uint8_t kMaxFrame = kFrameOverhead + kMaxPayload;  // [bytes] on the wire, at most

struct Frame {
  FrameKind kind = FrameKind::ack;
  uint8_t seq = 0;
  uint8_t ack = 0;
  uint8_t length = 0;  // [bytes] of payload
  uint8_t payload[kMaxPayload] = {};
};

// Writes `frame` as it goes on the wire into `out` (room for kMaxFrame bytes); returns the
// number of bytes, or 0 if the frame cannot be sent (payload longer than kMaxPayload).
size_t encode_frame(const Frame& frame, uint8_t* out);

// Bytes in, frames out, one byte at a time (an interrupt handler's pace). A frame that fails
// any check is dropped whole and counted; the decoder is in step again at the next 0x00.
class FrameDecoder {
 public:
  struct Counters {
    uint32_t frames = 0;     // good frames
    uint32_t bad_crc = 0;    // CRC mismatch: bit errors or lost bytes
    uint32_t malformed = 0;  // COBS broken, too short, unknown kind, the wrong length
    uint32_t overlong = 0;   // more bytes than any frame before a 0x00
  };

  // Takes one byte; true when it completed a good frame, which frame() then holds (until the
  // next call).
  bool push(uint8_t byte);
  const Frame& frame() const { return frame_; }
  const Counters& counters() const { return counters_; }
  // Forgets a partial frame (after the port was reopened).
  void reset() {
    used_ = 0;
    overlong_ = false;
  }

 private:
  bool finish();

  uint8_t buffer_[kMaxFrame] = {};
  uint8_t used_ = 0;
  bool overlong_ = false;
  Frame frame_;
  Counters counters_;
};

// Sequence arithmetic mod 256: how far `b` is ahead of `a` (0 … 255).
inline uint8_t seq_distance(uint8_t a, uint8_t b) { return static_cast<uint8_t>(b - a); }

}  // namespace protocol
}  // namespace mmprint
