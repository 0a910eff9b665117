// The host's side of the bridge protocol (docs/protocol.md), without the port: bytes in from
// the transport, bytes out to it, and the Device seam for the control loop on top. The serial
// driver (serial_device.hpp) runs it on a real port; tests run it against the bridge's own
// logic (protocol::BridgeCore) through a simulated line.
//
// The session: a reset frame, then `hello`; the bridge answers `identify`, and the link is up
// (its protocol version checked). configure() sends the boards' settings and resets the
// encoders; each write() is one `set_beta`, sent exactly once, in order; the bridge answers
// each with the encoders, which read() hands on — the 16-bit counters unwrapped to 32 bits,
// the bridge's millisecond clock to seconds. Commands wait in a bounded queue while the line
// is slow; a queue that fills up means the line is gone, and the link says so (health()).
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
  std::uint16_t watchdog_ms = 200;          // [ms] the bridge stops the motors after this silence
  std::size_t queue = 64;                   // commands waiting for the window (640 ms at 100 Hz)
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
  std::uint64_t commands_sent = 0;         // set_beta handed to the session
  std::uint64_t commands_applied = 0;  // … the bridge says it applied (its `applied`, unwrapped)
  std::uint64_t commands_dropped = 0;  // discarded by stop() before they went out
  std::size_t queued = 0;              // waiting for room in the window
  std::size_t in_flight = 0;           // sent, not yet acknowledged
  bool overflow = false;               // the queue filled up: the line cannot keep up
  std::uint32_t bridge_restarts = 0;   // resets the bridge announced, or out-of-step acks
  std::string last_error;              // the bridge's latest `error`, in words ("" if none)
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
  void queue(const std::uint8_t* payload, std::size_t n, Priority p);
  // Drops the queued commands (counted) and queues `payload` ahead of everything else.
  void drop_commands_for(const std::uint8_t* payload, std::size_t n);
  protocol::Configure configure_message(const BoardSettings& s) const;
  void handle(const protocol::Frame& f, std::uint32_t now_ms);
  void start_session(std::uint32_t now_ms);
  std::size_t put(const protocol::Frame& f, std::uint8_t* out, std::size_t room);

  struct Message {
    std::array<std::uint8_t, protocol::kMaxPayload> bytes;
    std::uint8_t length;
    bool command;  // a set_beta (counted, dropped by stop())
  };

  mutable std::mutex mutex_;
  std::function<void()> wake_;
  BridgeLinkOptions o_;
  protocol::Session session_;
  protocol::FrameDecoder decoder_;
  std::deque<Message> queue_;
  bool reset_due_ = true, connected_ = false;
  std::uint32_t hello_at_ = 0, status_at_ = 0, sent_at_ = 0;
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
