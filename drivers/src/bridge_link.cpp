#include "mmprint/drivers/bridge_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace mmprint::drivers {

namespace p = mmprint::protocol;

namespace {

std::string error_text(const p::Error& e) {
  const char* about = "a message";
  switch (static_cast<p::MessageId>(e.about)) {
    case p::MessageId::set_beta:
      about = "set_beta";
      break;
    case p::MessageId::configure:
      about = "configure";
      break;
    case p::MessageId::hello:
      about = "hello";
      break;
    default:
      break;
  }
  switch (e.code) {
    case p::ErrorCode::unknown_message:
      return fmt::format("the bridge does not know message 0x{:02X}", e.about);
    case p::ErrorCode::bad_message:
      return fmt::format("the bridge refused {} (0x{:02X}): wrong size or value", about, e.about);
    case p::ErrorCode::bus_error:
      return fmt::format("MD25 board {} did not answer on the I2C bus ({})", e.detail, about);
    case p::ErrorCode::stopped:
      return "the bridge's emergency stop is latched: commands refused until it is configured";
    case p::ErrorCode::version:
      return fmt::format("the bridge speaks protocol version {}, this host {}", e.detail,
                         p::kProtocolVersion);
  }
  return "the bridge reported an error";
}

}  // namespace

BridgeLink::BridgeLink(const BridgeLinkOptions& options) : o_(options), session_(options.session) {
  start_session(0);
}

void BridgeLink::start_session(std::uint32_t now_ms) {
  session_.restart();
  reset_due_ = true;
  session_number_ = static_cast<std::uint8_t>(session_number_ == 255 ? 1 : session_number_ + 1);
  answered_ = false;
  connected_ = false;
  health_.connected = false;
  hello_at_ = now_ms;
  last16_ = {};
  last_applied16_ = 0;
  have_counts_ = false;
  // The bridge's extruder count starts at 0 with its session: set-points handed over from now
  // on count from here (the steps in flight in the session before are void with it).
  zero_total_ = handed_total_ = extruder_total_;
  progress_at_ = now_ms;
  // `hello` goes when the bridge has sent our reset back, and nothing else until it answers:
  // nothing may be applied in a session the bridge might not have started.
}

void BridgeLink::reconnect(std::uint32_t now_ms) {
  std::lock_guard lock(mutex_);
  // The port came back; the bridge may have run on. The session goes on where it was (its
  // retransmissions fill the gap); if the bridge restarted meanwhile, it says so.
  decoder_.reset();
  hello_at_ = now_ms;
}

BridgeLink::Message& BridgeLink::queue(const std::uint8_t* payload, std::size_t n,
                                       Priority priority) {
  Message m{};
  std::copy_n(payload, n, m.bytes.begin());
  m.length = static_cast<std::uint8_t>(n);
  m.command = payload[0] == static_cast<std::uint8_t>(p::MessageId::set_beta);
  m.total = extruder_total_;
  if (priority == Priority::urgent) return queue_.emplace_front(m);
  return queue_.emplace_back(m);
}

void BridgeLink::lose(std::string why) {
  if (health_.lost) return;  // the first cause is the one to tell
  health_.lost = true;
  health_.lost_why = std::move(why);
}

p::Configure BridgeLink::configure_message(const BoardSettings& s) const {
  p::Configure c;
  c.mode = 0;
  c.acceleration = s.acceleration;
  c.regulation = s.regulation;
  c.md25_timeout = s.timeout;
  c.watchdog_ms = o_.watchdog_ms;
  return c;
}

void BridgeLink::configure(const BoardSettings& s) {
  {
    std::lock_guard lock(mutex_);
    settings_ = s;
    std::uint8_t b[p::kMaxPayload];
    // A set-point from before is void: it would go after the settings.
    health_.commands_dropped += static_cast<std::uint64_t>(
        std::erase_if(queue_, [](const Message& m) { return m.command; }));
    queue(b, p::encode(configure_message(s), b), Priority::normal);
    queue(b, p::encode(p::ResetEncoders{}, b), Priority::normal);  // zeroes the extruder's too
  }
  if (wake_) wake_();
}

void BridgeLink::write(const MotorCommand& command) {
  {
    std::lock_guard lock(mutex_);
    ++health_.commands_written;
    extruder_total_ += command.extruder;
    // A set-point still waiting is obsolete: this one replaces it, its extruder's steps
    // included (the total carries them).
    health_.commands_replaced += static_cast<std::uint64_t>(
        std::erase_if(queue_, [](const Message& m) { return m.command; }));
    if (queue_.size() >= o_.queue) {
      // Without set-points, only the link's own messages fill it: the line takes nothing.
      lose(fmt::format("{} messages wait and the line takes none", queue_.size()));
      ++health_.commands_dropped;
      return;
    }
    p::SetBeta m;
    std::copy(command.beta.begin(), command.beta.end(), m.beta);
    std::uint8_t b[p::kMaxPayload];
    queue(b, p::encode(m, b), Priority::normal);  // the total, extruder_total_, with it
  }
  if (wake_) wake_();
}

BridgeLink::Message& BridgeLink::drop_commands_for(const std::uint8_t* payload, std::size_t n) {
  // The set-points not handed over go, and the extruder's steps they carried with them: the
  // total goes back to the last one the bridge will have.
  health_.commands_dropped +=
      static_cast<std::uint64_t>(std::erase_if(queue_, [](const Message& m) { return m.command; }));
  health_.extruder_dropped += extruder_total_ - handed_total_;
  extruder_total_ = handed_total_;
  return queue(payload, n, Priority::urgent);
}

void BridgeLink::stop() {
  {
    std::lock_guard lock(mutex_);
    std::uint8_t b[p::kMaxPayload];
    drop_commands_for(b, p::encode(p::SetBeta{}, b));  // all 128, the extruder where it is
  }
  if (wake_) wake_();
}

void BridgeLink::emergency_stop() {
  {
    std::lock_guard lock(mutex_);
    std::uint8_t b[p::kMaxPayload];
    drop_commands_for(b, p::encode(p::EmergencyStop{}, b));
  }
  if (wake_) wake_();
}

bool BridgeLink::read(Telemetry& t) {
  std::lock_guard lock(mutex_);
  if (!fresh_) return false;
  t = telemetry_;
  fresh_ = false;
  return true;
}

bool BridgeLink::fresh() const {
  std::lock_guard lock(mutex_);
  return fresh_;
}

bool BridgeLink::connected() const {
  std::lock_guard lock(mutex_);
  return connected_;
}

bool BridgeLink::drain(double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (queue_.empty() && session_.in_flight() == 0) return true;
    }
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

LinkHealth BridgeLink::health() const {
  std::lock_guard lock(mutex_);
  LinkHealth h = health_;
  h.extruder_steps = extruder_total_;
  h.queued = queue_.size();
  h.in_flight = session_.in_flight();
  h.session = session_.counters();
  h.frames = decoder_.counters();
  return h;
}

void BridgeLink::on_bytes(const std::uint8_t* data, std::size_t n, std::uint32_t now_ms) {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < n; ++i)
    if (decoder_.push(data[i])) handle(decoder_.frame(), now_ms);
}

void BridgeLink::handle(const p::Frame& f, std::uint32_t now_ms) {
  if (!answered_) {
    // Until the bridge sends our reset back, what it sends is of a session before ours (an
    // earlier attempt's answers, acks of frames we no longer have): dropped unread.
    if (f.kind != p::FrameKind::reset || f.seq != session_number_) {
      ++health_.frames_before;
      return;
    }
    session_.receive(f, now_ms);  // the session starts over both ways
    answered_ = true;
    std::uint8_t b[p::kMaxPayload];
    session_.send(b, static_cast<std::uint8_t>(p::encode(p::Hello{}, b)));
    return;
  }
  const std::uint8_t in_flight = session_.in_flight();
  const p::Session::Event event = session_.receive(f, now_ms);
  if (session_.in_flight() < in_flight) progress_at_ = now_ms;  // new data acknowledged
  switch (event) {
    case p::Session::Event::reset:
    case p::Session::Event::out_of_step:
      if (!connected_) {
        // After the bridge answered our reset, before `identify`: it started again (its
        // announcement), or lost step. Not a restart to report: the session starts anew.
        start_session(now_ms);
        return;
      }
      // The bridge restarted (power, brown-out, its watchdog) and stopped every motor: what
      // was in flight is void. A new session; the settings go again.
      ++health_.bridge_restarts;
      health_.last_error = "the bridge restarted; it stopped every motor";
      start_session(now_ms);
      if (settings_) {
        std::uint8_t b[p::kMaxPayload];
        queue(b, p::encode(p::ResetEncoders{}, b), Priority::urgent);
        queue(b, p::encode(configure_message(*settings_), b), Priority::urgent);
      }
      return;
    case p::Session::Event::data: {
      const std::uint8_t id = p::message_id(f.payload, f.length);
      if (id == static_cast<std::uint8_t>(p::MessageId::identify)) {
        p::Identify m;
        if (p::decode(f.payload, f.length, m)) {
          health_.bridge = m;
          connected_ = m.protocol_version == p::kProtocolVersion;
          health_.connected = connected_;
          status_at_ = now_ms - o_.status_interval_ms;  // a status right away
        }
      } else if (id == static_cast<std::uint8_t>(p::MessageId::status)) {
        p::Status m;
        if (p::decode(f.payload, f.length, m)) {
          health_.status = m;
          telemetry_.battery = m.battery_dv[0] / 10.0;
          for (int i = 0; i < kMotors; ++i)
            telemetry_.currents[static_cast<std::size_t>(i)] = m.current_da[i] / 10.0;
        }
      } else if (id == static_cast<std::uint8_t>(p::MessageId::error)) {
        p::Error m;
        if (p::decode(f.payload, f.length, m)) health_.last_error = error_text(m);
      }
      return;
    }
    case p::Session::Event::datagram: {
      p::Encoders m;
      if (!p::decode(f.payload, f.length, m) || !connected_) return;
      // Unwrapped: each 16-bit difference is the motion since the last reading.
      for (int i = 0; i < kMotors; ++i) {
        const auto d = static_cast<std::int16_t>(
            static_cast<std::uint16_t>(m.counts[i]) -
            static_cast<std::uint16_t>(last16_[static_cast<std::size_t>(i)]));
        telemetry_.encoders[static_cast<std::size_t>(i)] += d;
        last16_[static_cast<std::size_t>(i)] = m.counts[i];
      }
      health_.commands_applied += static_cast<std::uint16_t>(m.applied - last_applied16_);
      last_applied16_ = m.applied;
      if (have_counts_) device_ms_ += static_cast<std::uint16_t>(m.time_ms - last_time16_);
      last_time16_ = m.time_ms;
      have_counts_ = true;
      telemetry_.time = static_cast<double>(device_ms_) * 1e-3;
      fresh_ = true;
      return;
    }
    default:
      return;
  }
}

std::size_t BridgeLink::put(const p::Frame& f, std::uint8_t* out, std::size_t room) {
  if (room < p::kMaxFrame) return 0;
  return p::encode_frame(f, out);
}

std::size_t BridgeLink::output(std::uint8_t* out, std::size_t room, std::uint32_t now_ms) {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  if (!connected_ && now_ms - hello_at_ >= o_.hello_interval_ms) start_session(now_ms);
  if (reset_due_ && room - n >= p::kMaxFrame) {
    // A 0x00 first ends whatever partial frame the bridge holds, then the reset.
    out[n++] = 0x00;
    n += put(p::Session::reset_frame(session_number_), out + n, room - n);
    reset_due_ = false;
  }
  if (connected_) {
    if (now_ms - status_at_ >= o_.status_interval_ms) {
      status_at_ = now_ms;
      std::uint8_t b[p::kMaxPayload];
      queue(b, p::encode(p::GetStatus{}, b), Priority::normal);
    }
    if (queue_.empty() && session_.in_flight() == 0 && now_ms - sent_at_ >= o_.heartbeat_ms) {
      std::uint8_t b[p::kMaxPayload];
      queue(b, p::encode(p::Heartbeat{}, b), Priority::normal);
    }
    while (!queue_.empty() && session_.free_slots() > 0) {
      Message m = queue_.front();
      queue_.pop_front();
      if (m.command) {
        // The extruder's total, from the bridge's zero. Two the bridge applies may differ by
        // less than 2^15 steps (it reads their 16-bit difference): a line that took nothing
        // for that long is lost, and the steps beyond are not sent.
        constexpr std::int64_t kLead = 32767;
        if (m.total - handed_total_ > kLead || handed_total_ - m.total > kLead) {
          lose(fmt::format("the extruder ran {} steps ahead of what the line took",
                           m.total - handed_total_));
          m.total = std::clamp(m.total, handed_total_ - kLead, handed_total_ + kLead);
        }
        p::SetBeta sb;
        p::decode(m.bytes.data(), m.length, sb);
        sb.extruder = static_cast<std::uint16_t>(m.total - zero_total_);
        m.length = static_cast<std::uint8_t>(p::encode(sb, m.bytes.data()));
        handed_total_ = m.total;
        ++health_.commands_sent;
      } else if (m.bytes[0] == static_cast<std::uint8_t>(p::MessageId::reset_encoders)) {
        zero_total_ = m.total;  // the bridge zeroes its extruder's count here
      }
      if (session_.in_flight() == 0) progress_at_ = now_ms;  // the clock starts with the wait
      session_.send(m.bytes.data(), m.length);
    }
    if (session_.in_flight() > 0 && now_ms - progress_at_ > o_.silence_ms)
      lose(fmt::format("the line acknowledged nothing for {:.1f} s",
                       (now_ms - progress_at_) * 1e-3));
  }
  p::Frame f;
  while (room - n >= p::kMaxFrame && session_.next_frame(now_ms, f)) {
    n += put(f, out + n, room - n);
    if (f.kind == p::FrameKind::data) sent_at_ = now_ms;
  }
  return n;
}

}  // namespace mmprint::drivers
