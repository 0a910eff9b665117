// One side of the link's reliable channel, over the frames of frame_codec.hpp: the same class
// runs in the host and in the bridge firmware (no heap, no exceptions, C++14; time is a
// millisecond counter the owner passes in).
//
// - Data frames carry sequence numbers; at most `window` of them are in flight, kept until
//   acknowledged. Every frame sent carries `ack`, the next sequence number expected, so
//   acknowledgements ride in the traffic; with nothing to carry them a bare ack is sent.
// - The receiver takes data only in order. A frame ahead of the expected one means one was
//   lost: it is dropped and answered by a nak, and the sender sends again from the missing
//   one (go-back-N: frames behind a loss were dropped too). A frame already taken (its ack
//   was lost) is not taken twice: it is acknowledged again.
// - A frame not acknowledged within the retransmission timeout (RTO) is sent again, and the
//   RTO doubles until an acknowledgement of new data comes (exponential backoff, ended by
//   progress as in QUIC, RFC 9002 6.2.1). The RTO follows the measured round trip as RFC 6298
//   sets it: SRTT and RTTVAR from each sample of a frame sent once (Karn: a resent frame's
//   round trip is ambiguous), RTO = SRTT + 4·RTTVAR, clamped.
// - A `reset` frame starts a session over, both ways: the side that sends it has restarted,
//   the side that receives it restarts (sequence numbers 0, nothing in flight). The host
//   numbers its resets and the bridge sends each number back in a reset of its own: what the
//   host hears before that answer belongs to a session before (bridge_link.hpp).
#pragma once

#include <stdint.h>

#include "mmprint/protocol/frame_codec.hpp"

namespace mmprint {
namespace protocol {

struct SessionConfig {
  uint8_t window = 4;          // data frames in flight (1 … Session::kMaxWindow)
  uint16_t rto_initial = 100;  // [ms] before the first round trip is measured
  uint16_t rto_min = 15;       // [ms] a floor: a few character times plus the peer's cycle
  uint16_t rto_max = 1000;     // [ms] the backoff's ceiling
};

struct SessionCounters {
  uint32_t sent = 0;          // data frames sent the first time
  uint32_t resent = 0;        // … sent again (timeout or nak)
  uint32_t timeouts = 0;      // RTO expiries
  uint32_t delivered = 0;     // data frames taken, in order
  uint32_t duplicates = 0;    // data frames received again (not taken)
  uint32_t out_of_order = 0;  // data frames ahead of a gap (dropped)
  uint32_t naks_sent = 0;
  uint32_t naks_received = 0;
  uint32_t stale_acks = 0;        // acks outside the window: the peer lost step (restarted?)
  uint32_t dropped_by_reset = 0;  // data frames in flight when the peer reset the session
};

class Session {
 public:
  static constexpr uint8_t kMaxWindow = 8;

  explicit Session(const SessionConfig& config = SessionConfig());

  // Both directions start over: sequence numbers 0, nothing in flight, the RTO as configured.
  void restart();

  // --- sending
  // Data frames that can be queued now.
  uint8_t free_slots() const { return static_cast<uint8_t>(window_ - in_flight()); }
  uint8_t in_flight() const { return static_cast<uint8_t>(tx_next_ - tx_base_); }
  // Queues a message for reliable delivery (sent by the next calls of next_frame); false,
  // nothing queued, when the window is full or the payload does not fit a frame.
  bool send(const uint8_t* payload, uint8_t length);

  // --- receiving
  enum class Event : uint8_t {
    none,         // an ack, a nak, a duplicate or a gap: nothing for the owner
    data,         // a data frame taken in order: its payload is the message
    datagram,     // a datagram: its payload is the message
    reset,        // the peer started a session over; so did we (restart())
    out_of_step,  // a bare ack or nak of what we never sent: the peer restarted
  };
  // Takes a good frame from the decoder.
  Event receive(const Frame& frame, uint32_t now_ms);

  // --- the wire
  // The next frame due now, if any: a data frame (new, or again after a nak or a timeout),
  // else a nak or an ack owed. Call until it returns false.
  bool next_frame(uint32_t now_ms, Frame& out);
  // A datagram to send now, carrying the current ack (which is then not owed).
  Frame datagram(const uint8_t* payload, uint8_t length);
  // A reset to send: `number` in its seq byte — the host's session number (1 … 255), which
  // the bridge sends back in a reset of its own; 0 in the bridge's announcement of its start.
  static Frame reset_frame(uint8_t number = 0);

  // --- state
  uint16_t rto() const { return rto_; }                                 // [ms] the current timeout
  uint16_t srtt() const { return static_cast<uint16_t>(srtt8_ >> 3); }  // [ms] 0 before a sample
  uint8_t expected() const { return rx_next_; }  // next sequence number taken
  const SessionCounters& counters() const { return counters_; }

 private:
  struct Slot {
    uint8_t payload[kMaxPayload];
    uint8_t length;
    uint32_t sent_at;  // [ms]
    bool due;          // to be sent (first time, or again)
    bool resent;       // sent more than once: no RTT sample (Karn)
  };
  Slot& slot(uint8_t seq) { return slots_[seq % kMaxWindow]; }
  void acknowledge(uint8_t ack, uint32_t now_ms, Event& event);
  void sample_rtt(uint32_t rtt_ms);
  Frame frame_of(FrameKind kind);

  SessionConfig config_;
  uint8_t window_;
  Slot slots_[kMaxWindow];
  uint8_t tx_base_ = 0, tx_next_ = 0;  // oldest unacknowledged, next to assign
  uint8_t rx_next_ = 0;                // next sequence number taken
  bool ack_owed_ = false, nak_owed_ = false;
  uint8_t nak_for_ = 0;  // the gap the last nak asked for
  uint32_t nak_at_ = 0;  // [ms] when
  bool nak_sent_ = false;
  uint16_t rto_;                      // [ms]
  uint32_t srtt8_ = 0, rttvar4_ = 0;  // [ms/8], [ms/4] (fixed point, as in TCP stacks)
  bool have_rtt_ = false;
  SessionCounters counters_;
};

}  // namespace protocol
}  // namespace mmprint
