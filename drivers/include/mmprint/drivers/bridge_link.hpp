// The host's side of the bridge protocol (docs/protocol.md), without the port: bytes in from
// the transport, bytes out to it, and the Device seam for the control loop on top. The serial
// driver (serial_device.hpp) runs it on a real port; tests run it against the bridge's own
// logic (protocol::BridgeCore) through a simulated line.
//
// The session: a reset frame carrying the session's number (1 … 255, a new one at each
// attempt); the bridge sends the number back in a reset of its own, and from then on all it
// sends belongs to this session — until then the link takes nothing it hears, since what the
// bridge sent in a session before may still be on its way (its acks would acknowledge frames
// of this one). Then `hello`; the bridge answers `identify`, and the link is up (its protocol
// version checked). configure() sends the boards' settings and resets the
// encoders; each write() is a set-point (the five speed bytes and the extruder's running
// total): it replaces the one still waiting for room in the session's window, if any, since
// a newer set-point makes an older one obsolete — so a slow or lossy line lowers the rate at
// which set-points reach the bridge, it does not pile them up. Those handed to the session go
// exactly once, in order; the bridge answers each with the encoders, which read() hands on —
// the 16-bit counters unwrapped to 32 bits, the bridge's millisecond clock to seconds. The
// extruder's steps travel as a running total (messages.hpp), so a replaced set-point loses
// none. Only a line that acknowledges nothing for `silence_ms` while frames wait is lost, and
// the link says so (health()).
//
// Thread safety: the transport's calls (on_bytes, output) and the control loop's (the Device
// interface) may come from different threads; each takes a short lock, none waits on I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "mmprint/drivers/device.hpp"
#include "mmprint/protocol/frame_codec.hpp"
#include "mmprint/protocol/messages.hpp"
#include "mmprint/protocol/session.hpp"

namespace mmprint::drivers {

struct BridgeLinkOptions {
  std::uint16_t watchdog_ms = 200;  // [ms] the bridge stops the motors after this silence
  std::size_t queue = 64;           // messages waiting for the window (set-points: one)
  // [ms] frames in flight and nothing acknowledged for this long: the line is lost. Three
  // times the retransmission backoff's ceiling (1 s): a 200-ms stall and the backoff after it
  // (up to the ceiling) stay well inside it.
  std::uint32_t silence_ms = 3000;
  std::uint32_t hello_interval_ms = 250;    // [ms] between attempts while the bridge is silent
  std::uint32_t status_interval_ms = 1000;  // [ms] between `get_status` polls
  std::uint32_t heartbeat_ms = 50;          // [ms] of silence from the host before a heartbeat
  protocol::SessionConfig session;
};

// What the link knows of itself, for the host's messages.
struct LinkHealth {
  bool connected = false;  // `identify` received in this session
  std::optional<protocol::Identify> bridge;
  std::optional<protocol::Status> status;  // the latest
  std::uint64_t commands_written = 0;      // set-points the control loop wrote
  std::uint64_t commands_sent = 0;         // set_beta handed to the session
  std::uint64_t commands_applied = 0;   // … the bridge says it applied (its `applied`, unwrapped)
  std::uint64_t commands_replaced = 0;  // replaced, waiting, by a newer set-point
  std::uint64_t commands_dropped = 0;   // discarded by stop() before they went out
  std::int64_t extruder_steps = 0;      // the extruder's total as written, less what stop() dropped
  std::int64_t extruder_dropped = 0;    // steps stop() dropped before they went out
  std::size_t queued = 0;               // waiting for room in the window
  std::size_t in_flight = 0;            // sent, not yet acknowledged
  bool lost = false;                    // nothing acknowledged for silence_ms (or the queue full)
  std::string lost_why;                 // … in words
  std::uint32_t bridge_restarts = 0;    // resets the bridge announced, or out-of-step acks
  std::uint64_t frames_before = 0;      // heard before the bridge answered our reset: dropped
  std::string last_error;               // the bridge's latest `error`, in words ("" if none)
  protocol::SessionCounters session;
  protocol::FrameDecoder::Counters frames;
};

class BridgeLink : public Device {
 public:
  explicit BridgeLink(const BridgeLinkOptions& options = {});

  // --- the transport side
  // Bytes read from the port, at `now_ms` of the host's steady clock.
  void on_bytes(const std::uint8_t* data, std::size_t n, std::uint32_t now_ms);
  // The bytes to write now (whole frames, at most `room` bytes); empty when nothing is due.
  std::size_t output(std::uint8_t* out, std::size_t room, std::uint32_t now_ms);
  // The port was (re)opened: start a new session.
  void reconnect(std::uint32_t now_ms);

  // --- the Device seam (the control loop)
  void configure(const BoardSettings& settings) override;
  void write(const MotorCommand& command) override;
  bool read(Telemetry& telemetry) override;
  void stop() override;  // drops queued commands, sends all-stop ahead of anything else
  // M112: every motor to stop at once and latched in the bridge until configure().
  void emergency_stop();

  LinkHealth health() const;
  bool connected() const;
  bool fresh() const;  // a reading read() has not handed on yet
  // Called (outside the lock) when the control loop queued something: the transport may send
  // it now instead of at its next tick.
  void set_wake(std::function<void()> wake) { wake_ = std::move(wake); }
  // Waits until every queued message has been sent and acknowledged (the transport keeps
  // running meanwhile); false if that takes longer than `timeout_s`.
  bool drain(double timeout_s);

 private:
  enum class Priority { normal, urgent };
  struct Message;
  Message& queue(const std::uint8_t* payload, std::size_t n, Priority p);
  // Drops the queued set-points (counted, with their extruder steps) and queues `payload`
  // ahead of everything else.
  Message& drop_commands_for(const std::uint8_t* payload, std::size_t n);
  void lose(std::string why);
  protocol::Configure configure_message(const BoardSettings& s) const;
  void handle(const protocol::Frame& f, std::uint32_t now_ms);
  void start_session(std::uint32_t now_ms);
  std::size_t put(const protocol::Frame& f, std::uint8_t* out, std::size_t room);

  struct Message {
    std::array<std::uint8_t, protocol::kMaxPayload> bytes;
    std::uint8_t length;
    bool command;  // a set_beta (counted, replaced by a newer one, dropped by stop())
    // A set_beta: the extruder's total it carries (written into its bytes when it is handed to
    // the session, from that session's zero); a reset_encoders: the total it zeroes the
    // bridge's count at.
    std::int64_t total;
  };

  mutable std::mutex mutex_;
  std::function<void()> wake_;
  BridgeLinkOptions o_;
  protocol::Session session_;
  protocol::FrameDecoder decoder_;
  std::deque<Message> queue_;
  bool reset_due_ = true, connected_ = false;
  std::uint8_t session_number_ = 0;  // the latest reset's (1 … 255)
  bool answered_ = false;            // the bridge sent it back: what it sends is this session's
  std::uint32_t hello_at_ = 0, status_at_ = 0, sent_at_ = 0;
  std::uint32_t progress_at_ = 0;  // [ms] the last acknowledgement of new data (or window opened)
  // The extruder: the total written; the one of the last set_beta handed to the session; the
  // total at which the bridge's count is 0.
  std::int64_t extruder_total_ = 0, handed_total_ = 0, zero_total_ = 0;
  bool hello_sent_ = false;
  std::optional<BoardSettings> settings_;  // resent after a reconnect
  // Telemetry, unwrapped.
  Telemetry telemetry_;
  bool fresh_ = false, have_counts_ = false;
  std::array<std::int16_t, kMotors> last16_{};
  std::uint16_t last_time16_ = 0, last_applied16_ = 0;
  std::uint64_t device_ms_ = 0;
  LinkHealth health_;
};

}  // namespace mmprint::drivers
