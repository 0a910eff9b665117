#include "mmprint/protocol/bridge_core.hpp"

namespace mmprint {
namespace protocol {

namespace {

// Where each motor is: board, speed register, encoder's first register, current register.
struct Where {
  uint8_t board, speed, encoder, current;
};
const Where kWhere[kBridgeMotors] = {
    {0, 0, 2, 11}, {0, 1, 6, 12}, {1, 0, 2, 11}, {2, 0, 2, 11}, {2, 1, 6, 12}};

constexpr uint8_t kRegBattery = 10, kRegAcceleration = 14, kRegMode = 15, kRegCommand = 16;
constexpr uint8_t kResetEncoders = 0x20, kRegulationOff = 0x30, kRegulationOn = 0x31,
                  kTimeoutOff = 0x32, kTimeoutOn = 0x33;

}  // namespace

BridgeCore::BridgeCore(Md25Bus& bus, const BridgeSetup& setup, Extruder* extruder)
    : bus_(bus),
      extruder_(extruder),
      setup_(setup),
      session_(),
      decoder_(),
      watchdog_ms_(setup.watchdog_ms) {
  for (uint8_t i = 0; i < kReplies; ++i) reply_length_[i] = 0;
  for (uint8_t i = 0; i < kMaxPayload; ++i) telemetry_[i] = 0;
}

void BridgeCore::probe() {
  boards_found_ = 0;
  for (uint8_t b = 0; b < kBoards; ++b) {
    uint8_t revision = 0;
    if (bus_.read(b, 13, &revision, 1))
      boards_found_ = static_cast<uint8_t>(boards_found_ | (1u << b));
  }
}

void BridgeCore::start(uint32_t now_ms, uint16_t reset_flags) {
  reset_flags_ = reset_flags;
  probe();
  stop_all();
  zero_extruder();
  session_.restart();
  last_good_ = now_ms;
  watchdog_tripped_ = true;  // stopped, and nothing to report: no command came yet
  watchdog_event_ = false;
  announce_ = true;
  answer_reset_ = 0;
}

void BridgeCore::zero_extruder() {
  extruder_total_ = 0;
  extruder_owed_ = 0;
}

void BridgeCore::stop_all() {
  if (extruder_) {
    const int32_t owed = static_cast<int32_t>(extruder_owed_) + extruder_->stop();
    extruder_owed_ = static_cast<int16_t>(owed > 32767 ? 32767 : owed < -32767 ? -32767 : owed);
  }
  commanded_ = false;  // the next command's spacing is not the period
  // Mode 0 (offset binary) stops at 128, mode 1 (signed) at 0: the mode register says which.
  for (uint8_t b = 0; b < kBoards; ++b) {
    uint8_t mode = 0;
    const bool known = bus_.read(b, kRegMode, &mode, 1);
    const uint8_t stop = known && mode == 1 ? 0 : 128;
    const uint8_t both[2] = {stop, stop};
    if (!known || !bus_.write(b, 0, both, 2)) ++stats_.bus_errors;
  }
  moving_ = false;
}

bool BridgeCore::reply(const uint8_t* payload, uint8_t length) {
  if (reply_count_ == 0 && session_.free_slots() > 0) return session_.send(payload, length);
  if (reply_count_ == kReplies) return false;  // the host is not reading: drop the newest
  const uint8_t at = static_cast<uint8_t>((reply_head_ + reply_count_) % kReplies);
  for (uint8_t i = 0; i < length; ++i) replies_[at][i] = payload[i];
  reply_length_[at] = length;
  ++reply_count_;
  return true;
}

void BridgeCore::refuse(ErrorCode code, uint8_t about, uint8_t detail) {
  ++stats_.refused;
  Error e;
  e.code = code;
  e.about = about;
  e.detail = detail;
  uint8_t p[kMaxPayload];
  reply(p, static_cast<uint8_t>(encode(e, p)));
}

void BridgeCore::apply(const SetBeta& m, uint32_t now_ms) {
  // The speeds, one bus write per board, then the counters, one read per board.
  const uint8_t wheels[2] = {m.beta[0], m.beta[1]}, rot[1] = {m.beta[2]},
                screws[2] = {m.beta[3], m.beta[4]};
  bool ok = true;
  uint8_t failed = 0;
  // The extruder first (it needs no bus), over the period the commands come at: a running
  // average (¾ old, ¼ new) of their spacing, 2 … 100 ms.
  if (commanded_) {
    uint32_t gap = now_ms - last_command_;
    gap = gap < 2 ? 2 : gap > 100 ? 100 : gap;
    period_x16_ = static_cast<uint16_t>((3u * period_x16_ + 16u * gap) / 4u);
  }
  commanded_ = true;
  last_command_ = now_ms;
  // The watchdog is fed here alone: by a new command (the session hands each sequence number
  // over once), not by heartbeats, statuses, acks or a frame heard again.
  last_good_ = now_ms;
  watchdog_tripped_ = false;
  // The extruder's total: the difference from the last one is what to make (as a 16-bit
  // difference, so that the total may wrap), with what a watchdog stop left undone.
  int32_t steps = extruder_owed_;
  if (m.has_extruder) {
    steps += static_cast<int16_t>(static_cast<uint16_t>(m.extruder - extruder_total_));
    extruder_total_ = m.extruder;
  }
  extruder_owed_ = 0;
  steps = steps > 32767 ? 32767 : steps < -32767 ? -32767 : steps;
  if (extruder_)
    extruder_->add_steps(static_cast<int16_t>(steps),
                         static_cast<uint16_t>((period_x16_ + 8) / 16));
  if (!bus_.write(0, 0, wheels, 2)) ok = false, failed = 0;
  if (!bus_.write(1, 0, rot, 1)) ok = false, failed = 1;
  if (!bus_.write(2, 0, screws, 2)) ok = false, failed = 2;
  ++stats_.commands;
  ++applied_;
  const uint8_t stop = mode_ == 1 ? 0 : 128;
  moving_ = false;
  for (uint8_t i = 0; i < kBridgeMotors; ++i) moving_ = moving_ || m.beta[i] != stop;
  Encoders e;
  e.time_ms = static_cast<uint16_t>(now_ms & 0xFFFF);
  e.applied = applied_;
  uint8_t regs[8];
  for (uint8_t b = 0; b < kBoards; ++b) {
    const uint8_t n = b == 1 ? 4 : 8;
    if (!bus_.read(b, 2, regs, n)) {
      ok = false;
      failed = b;
      continue;
    }
    for (uint8_t i = 0; i < kBridgeMotors; ++i) {
      if (kWhere[i].board != b) continue;
      const uint8_t at = static_cast<uint8_t>(kWhere[i].encoder - 2);  // highest byte first
      e.counts[i] = static_cast<int16_t>((static_cast<uint16_t>(regs[at + 2]) << 8) | regs[at + 3]);
    }
  }
  telemetry_length_ = static_cast<uint8_t>(encode(e, telemetry_));
  if (!ok) {
    ++stats_.bus_errors;
    refuse(ErrorCode::bus_error, static_cast<uint8_t>(MessageId::set_beta), failed);
  }
}

void BridgeCore::handle(const Frame& f, uint32_t now_ms) {
  ++stats_.messages;
  const uint8_t id = message_id(f.payload, f.length);
  uint8_t out[kMaxPayload];
  switch (static_cast<MessageId>(id)) {
    case MessageId::hello: {
      Hello h;
      if (!decode(f.payload, f.length, h)) break;
      if (h.protocol_version != kProtocolVersion) {
        refuse(ErrorCode::version, id, kProtocolVersion);
        return;
      }
      probe();
      Identify idm;
      for (int i = 0; i < 3; ++i) idm.firmware[i] = setup_.firmware[i];
      idm.boards_found = boards_found_;
      idm.watchdog_ms = watchdog_ms_;
      reply(out, static_cast<uint8_t>(encode(idm, out)));
      return;
    }
    case MessageId::set_beta: {
      SetBeta m;
      if (!decode(f.payload, f.length, m)) break;
      if (estop_) {
        refuse(ErrorCode::stopped, id, 0);
        return;
      }
      apply(m, now_ms);
      return;
    }
    case MessageId::reset_encoders: {
      ResetEncoders m;
      if (!decode(f.payload, f.length, m)) break;
      const uint8_t cmd = kResetEncoders;
      for (uint8_t b = 0; b < kBoards; ++b)
        if (!bus_.write(b, kRegCommand, &cmd, 1)) ++stats_.bus_errors;
      zero_extruder();  // the host zeroed its count with the encoders'
      return;
    }
    case MessageId::configure: {
      Configure m;
      if (!decode(f.payload, f.length, m)) break;
      for (uint8_t b = 0; b < kBoards; ++b) {
        const uint8_t regulation = m.regulation ? kRegulationOn : kRegulationOff;
        const uint8_t timeout = m.md25_timeout ? kTimeoutOn : kTimeoutOff;
        if (!bus_.write(b, kRegMode, &m.mode, 1) ||
            !bus_.write(b, kRegAcceleration, &m.acceleration, 1) ||
            !bus_.write(b, kRegCommand, &regulation, 1) || !bus_.write(b, kRegCommand, &timeout, 1))
          ++stats_.bus_errors;
      }
      mode_ = m.mode;
      stop_all();  // in the new mode's own stop value
      zero_extruder();
      watchdog_ms_ = m.watchdog_ms;
      estop_ = false;
      return;
    }
    case MessageId::get_status: {
      GetStatus m;
      if (!decode(f.payload, f.length, m)) break;
      Status s;
      for (uint8_t b = 0; b < kBoards; ++b)
        if (!bus_.read(b, kRegBattery, &s.battery_dv[b], 1)) ++stats_.bus_errors;
      for (uint8_t i = 0; i < kBridgeMotors; ++i)
        if (!bus_.read(kWhere[i].board, kWhere[i].current, &s.current_da[i], 1))
          ++stats_.bus_errors;
      uint16_t flags = 0;
      for (uint8_t b = 0; b < kBoards; ++b)
        if (!(boards_found_ & (1u << b)))
          flags = static_cast<uint16_t>(flags | (kBoardMissing0 << b));
      if (watchdog_event_) flags |= kWatchdogStop;
      watchdog_event_ = false;
      if (estop_) flags |= kEmergencyStop;
      flags = static_cast<uint16_t>(flags | reset_flags_);
      reset_flags_ = 0;
      s.flags = flags;
      const FrameDecoder::Counters& c = decoder_.counters();
      s.bad_frames = static_cast<uint16_t>(c.bad_crc + c.malformed + c.overlong);
      s.commands = session_.counters().delivered;
      reply(out, static_cast<uint8_t>(encode(s, out)));
      return;
    }
    case MessageId::emergency_stop: {
      EmergencyStop m;
      if (!decode(f.payload, f.length, m)) break;
      stop_all();
      extruder_owed_ = 0;  // what was due is dropped: the emergency stop is for good
      estop_ = true;
      return;
    }
    case MessageId::heartbeat: {
      Heartbeat m;
      if (!decode(f.payload, f.length, m)) break;
      return;
    }
    default:
      refuse(ErrorCode::unknown_message, id, 0);
      return;
  }
  refuse(ErrorCode::bad_message, id, f.length);  // a known id with the wrong size or values
}

void BridgeCore::receive(uint8_t byte, uint32_t now_ms) {
  if (!decoder_.push(byte)) return;
  const Frame& f = decoder_.frame();
  switch (session_.receive(f, now_ms)) {
    case Session::Event::data:
      handle(f, now_ms);
      break;
    case Session::Event::reset:
      // The host starts a session: a clean slate, motors stopped until it commands them. It
      // needs no announcement of ours any more (one sent after its reset would read as a
      // restart of the bridge).
      announce_ = false;
      answer_reset_ = f.seq;  // its number goes back: from there on, all we send is this session's
      applied_ = 0;
      reply_count_ = 0;
      telemetry_length_ = 0;
      stop_all();
      zero_extruder();
      break;
    case Session::Event::out_of_step:
      // An ack from before our last reset, still on its way: dropped. (If the host truly ran a
      // session we do not know, its data frames are out of step too; our nak tells it.)
      break;
    default:
      break;
  }
}

uint8_t BridgeCore::transmit(uint8_t* out, uint32_t now_ms) {
  if (announce_) {
    announce_ = false;
    session_.restart();
    return static_cast<uint8_t>(encode_frame(Session::reset_frame(0), out));
  }
  if (answer_reset_ != 0) {
    const Frame f = Session::reset_frame(answer_reset_);
    answer_reset_ = 0;
    return static_cast<uint8_t>(encode_frame(f, out));
  }
  while (reply_count_ > 0 && session_.free_slots() > 0) {
    session_.send(replies_[reply_head_], reply_length_[reply_head_]);
    reply_head_ = static_cast<uint8_t>((reply_head_ + 1) % kReplies);
    --reply_count_;
  }
  if (telemetry_length_ > 0) {
    const Frame f = session_.datagram(telemetry_, telemetry_length_);
    telemetry_length_ = 0;
    return static_cast<uint8_t>(encode_frame(f, out));
  }
  Frame f;
  if (session_.next_frame(now_ms, f)) return static_cast<uint8_t>(encode_frame(f, out));
  return 0;
}

void BridgeCore::tick(uint32_t now_ms) {
  if (!watchdog_tripped_ && now_ms - last_good_ >= watchdog_ms_) {
    // Stopped whether or not they run (a write the boards missed); counted and reported only
    // if something was moving.
    if (moving_) {
      ++stats_.watchdog_stops;
      watchdog_event_ = true;
    }
    stop_all();
    watchdog_tripped_ = true;
  }
}

}  // namespace protocol
}  // namespace mmprint
