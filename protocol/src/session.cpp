#include "mmprint/protocol/session.hpp"

namespace mmprint {
namespace protocol {

namespace {
inline uint16_t clamp16(uint32_t v, uint16_t lo, uint16_t hi) {
  return static_cast<uint16_t>(v < lo ? lo : v > hi ? hi : v);
}
}  // namespace

Session::Session(const SessionConfig& config)
    : config_(config),
      window_(config.window < 1            ? 1
              : config.window > kMaxWindow ? kMaxWindow
                                           : config.window),
      slots_(),
      rto_(config.rto_initial) {
  restart();
}

void Session::restart() {
  for (Slot& s : slots_) s = Slot();
  tx_base_ = tx_next_ = 0;
  rx_next_ = 0;
  ack_owed_ = nak_owed_ = nak_sent_ = false;
  rto_ = clamp16(config_.rto_initial, config_.rto_min, config_.rto_max);
  srtt8_ = rttvar4_ = 0;
  have_rtt_ = false;
}

bool Session::send(const uint8_t* payload, uint8_t length) {
  if (free_slots() == 0 || length == 0 || length > kMaxPayload) return false;
  Slot& s = slot(tx_next_);
  for (uint8_t i = 0; i < length; ++i) s.payload[i] = payload[i];
  s.length = length;
  s.due = true;
  s.resent = false;
  s.sent_at = 0;
  ++tx_next_;
  return true;
}

void Session::sample_rtt(uint32_t r) {
  // RFC 6298, section 2, in the fixed point of TCP stacks: srtt8 = 8·SRTT, rttvar4 = 4·RTTVAR.
  if (!have_rtt_) {
    srtt8_ = r << 3;
    rttvar4_ = r << 1;  // RTTVAR = R/2
    have_rtt_ = true;
  } else {
    const uint32_t srtt = srtt8_ >> 3;
    const uint32_t err = r > srtt ? r - srtt : srtt - r;
    rttvar4_ = rttvar4_ - (rttvar4_ >> 2) + err;  // RTTVAR += (|err| − RTTVAR)/4
    srtt8_ = srtt8_ - (srtt8_ >> 3) + r;          // SRTT += (R − SRTT)/8
  }
  rto_ = clamp16((srtt8_ >> 3) + rttvar4_, config_.rto_min, config_.rto_max);  // SRTT + 4·RTTVAR
}

void Session::acknowledge(uint8_t ack, uint32_t now_ms, Event& event) {
  const uint8_t d = seq_distance(tx_base_, ack);
  if (d > in_flight()) {
    // An ack of what was never sent. Over a serial line nothing arrives out of order, so the
    // peer has lost step with us (it restarted, or we did).
    ++counters_.stale_acks;
    event = Event::out_of_step;
    return;
  }
  if (d == 0) return;
  // The newest frame this ack covers gives the round trip, unless it was sent twice.
  const Slot& newest = slot(static_cast<uint8_t>(ack - 1));
  if (!newest.resent && !newest.due) sample_rtt(now_ms - newest.sent_at);
  tx_base_ = ack;
  // Progress ends the backoff (as QUIC does, RFC 9002 section 6.2.1): on a lossy line nearly
  // every frame is sent twice, Karn's rule leaves no sample to bring the RTO down, and a
  // backoff held until one would choke the link at the RTO's ceiling.
  if (have_rtt_)
    rto_ = clamp16((srtt8_ >> 3) + rttvar4_, config_.rto_min, config_.rto_max);
  else
    rto_ = clamp16(config_.rto_initial, config_.rto_min, config_.rto_max);
}

Session::Event Session::receive(const Frame& f, uint32_t now_ms) {
  Event event = Event::none;
  if (f.kind == FrameKind::reset) {
    // The peer started over, both ways: so do we. What we had in flight belonged to the
    // session before and is dropped (counted); the owner decides what that means.
    counters_.dropped_by_reset += in_flight();
    restart();
    return Event::reset;
  }
  acknowledge(f.ack, now_ms, event);
  // An ack out of step in a bare ack or nak is all the frame says: the peer lost step. In a
  // data frame or datagram it is most likely an ack from before a reset still on its way; the
  // frame's message is good and is taken (a peer that truly runs another session shows it by
  // its sequence numbers, and our nak tells it).
  if (event == Event::out_of_step && f.kind != FrameKind::data && f.kind != FrameKind::datagram)
    return event;
  switch (f.kind) {
    case FrameKind::nak:
      // Everything from the missing one on goes again, now.
      ++counters_.naks_received;
      for (uint8_t s = tx_base_; s != tx_next_; ++s) {
        Slot& sl = slot(s);
        if (!sl.due) sl.resent = true;
        sl.due = true;
      }
      return Event::none;
    case FrameKind::data:
      if (f.seq == rx_next_) {
        ++rx_next_;
        ++counters_.delivered;
        ack_owed_ = true;
        nak_sent_ = false;
        return Event::data;
      }
      if (seq_distance(f.seq, rx_next_) <= 128) {
        // Behind: taken before, its acknowledgement lost. Acknowledge again.
        ++counters_.duplicates;
        ack_owed_ = true;
      } else {
        // Ahead: one before it was lost. Ask for it — once per gap and round trip.
        ++counters_.out_of_order;
        if (!nak_sent_ || nak_for_ != rx_next_ || now_ms - nak_at_ >= rto_) {
          nak_owed_ = true;
          nak_for_ = rx_next_;
          nak_at_ = now_ms;
          nak_sent_ = true;
        }
      }
      return Event::none;
    case FrameKind::datagram:
      return Event::datagram;
    default:
      return Event::none;
  }
}

Frame Session::frame_of(FrameKind kind) {
  Frame f;
  f.kind = kind;
  f.ack = rx_next_;
  ack_owed_ = false;
  return f;
}

bool Session::next_frame(uint32_t now_ms, Frame& out) {
  // A timeout: the oldest frame in flight waited an RTO. Send everything in flight again.
  if (in_flight() > 0) {
    const Slot& oldest = slot(tx_base_);
    if (!oldest.due && now_ms - oldest.sent_at >= rto_) {
      ++counters_.timeouts;
      for (uint8_t s = tx_base_; s != tx_next_; ++s) {
        Slot& sl = slot(s);
        if (!sl.due) sl.resent = true;
        sl.due = true;
      }
      rto_ = clamp16(2u * rto_, config_.rto_min, config_.rto_max);  // backoff
    }
  }
  for (uint8_t s = tx_base_; s != tx_next_; ++s) {
    Slot& sl = slot(s);
    if (!sl.due) continue;
    out = frame_of(FrameKind::data);
    out.seq = s;
    out.length = sl.length;
    for (uint8_t i = 0; i < sl.length; ++i) out.payload[i] = sl.payload[i];
    sl.due = false;
    sl.sent_at = now_ms;
    if (sl.resent) {
      ++counters_.resent;
    } else {
      ++counters_.sent;
    }
    return true;
  }
  if (nak_owed_) {
    nak_owed_ = false;
    ++counters_.naks_sent;
    out = frame_of(FrameKind::nak);
    return true;
  }
  if (ack_owed_) {
    out = frame_of(FrameKind::ack);
    return true;
  }
  return false;
}

Frame Session::datagram(const uint8_t* payload, uint8_t length) {
  Frame f = frame_of(FrameKind::datagram);
  f.length = length > kMaxPayload ? kMaxPayload : length;
  for (uint8_t i = 0; i < f.length; ++i) f.payload[i] = payload[i];
  return f;
}

Frame Session::reset_frame(uint8_t number) {
  Frame f;
  f.kind = FrameKind::reset;
  f.seq = number;
  f.ack = 0;
  return f;
}

}  // namespace protocol
}  // namespace mmprint
