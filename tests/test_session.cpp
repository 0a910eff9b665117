// The reliable channel (protocol/session) over a simulated serial line with the faults of a
// real one: every message arrives exactly once and in order whatever the line does, the
// round-trip estimate follows the line, and a restart on one side is seen by the other.
#include <gtest/gtest.h>

#include <cstring>
#include <deque>
#include <random>
#include <vector>

#include "mmprint/protocol/frame_codec.hpp"
#include "mmprint/protocol/session.hpp"
#include "serial_line.hpp"

using namespace mmprint::protocol;
using mmprint::testing::Faults;
using mmprint::testing::Line;

namespace {

// One side: its session, its decoder, and the messages it was given by the other side.
struct Side {
  Session session;
  FrameDecoder decoder;
  std::deque<std::uint32_t> backlog;  // messages the application wants sent, not yet queued
  std::vector<std::uint32_t> got;     // messages delivered, in order
  int datagrams = 0;
  int resets = 0, out_of_step = 0;

  explicit Side(const SessionConfig& c) : session(c) {}

  void pump(Line& out, int now) {
    while (!backlog.empty() && session.free_slots() > 0) {
      std::uint8_t p[5] = {0x10};
      std::memcpy(p + 1, &backlog.front(), 4);
      ASSERT_TRUE(session.send(p, 5));
      backlog.pop_front();
    }
    Frame f;
    while (!out.busy(now) && session.next_frame(static_cast<std::uint32_t>(now), f)) {
      std::vector<std::uint8_t> w(kMaxFrame);
      w.resize(encode_frame(f, w.data()));
      out.send(w, now);
    }
  }
  void take(Line& in, int now) {
    for (const std::uint8_t b : in.arrive(now)) {
      if (!decoder.push(b)) continue;
      const Frame& f = decoder.frame();
      switch (session.receive(f, static_cast<std::uint32_t>(now))) {
        case Session::Event::data: {
          std::uint32_t v = 0;
          ASSERT_EQ(f.length, 5);
          std::memcpy(&v, f.payload + 1, 4);
          got.push_back(v);
          break;
        }
        case Session::Event::datagram:
          ++datagrams;
          break;
        case Session::Event::reset:
          ++resets;
          break;
        case Session::Event::out_of_step:
          ++out_of_step;
          break;
        default:
          break;
      }
    }
  }
};

struct Outcome {
  std::vector<std::uint32_t> host_got, bridge_got;
  int bridge_datagrams = 0;
  SessionCounters host, bridge;
  long lost = 0, flipped = 0;
  std::uint16_t host_srtt = 0;
};

// The host sends a command every period (as the control loop does) and the bridge answers
// each with a datagram and, every tenth, a data message of its own; then both drain.
Outcome run(const Faults& faults, int commands, int period_ms = 10, int latency_ms = 2,
            unsigned seed = 1) {
  SessionConfig c;
  Side host(c), bridge(c);
  Line down(faults, seed, latency_ms), up(faults, seed + 100, latency_ms);
  std::uint32_t next = 1, answers = 1;
  const int end = commands * period_ms + 20000;
  for (int now = 0; now < end; ++now) {
    if (now % period_ms == 0 && next <= static_cast<std::uint32_t>(commands))
      host.backlog.push_back(next++);
    host.pump(down, now);
    bridge.take(down, now);
    while (bridge.got.size() >= answers * 10) bridge.backlog.push_back(answers++);
    if (now % period_ms == 1) {  // telemetry, the bridge's cycle after the command
      const std::uint8_t t[3] = {0x90, 1, 2};
      const Frame f = bridge.session.datagram(t, 3);
      std::vector<std::uint8_t> w(kMaxFrame);
      w.resize(encode_frame(f, w.data()));
      up.send(w, now);
    }
    bridge.pump(up, now);
    host.take(up, now);
    if (next > static_cast<std::uint32_t>(commands) && host.backlog.empty() &&
        host.session.in_flight() == 0 && bridge.session.in_flight() == 0 && bridge.backlog.empty())
      break;
  }
  Outcome o;
  o.host_got = host.got;
  o.bridge_got = bridge.got;
  o.bridge_datagrams = host.datagrams;
  o.host = host.session.counters();
  o.bridge = bridge.session.counters();
  o.lost = down.lost() + up.lost();
  o.flipped = down.flipped() + up.flipped();
  o.host_srtt = host.session.srtt();
  return o;
}

void expect_exactly_once(const std::vector<std::uint32_t>& got, int n, const char* what) {
  ASSERT_EQ(got.size(), static_cast<std::size_t>(n)) << what;
  for (int i = 0; i < n; ++i)
    ASSERT_EQ(got[static_cast<std::size_t>(i)], static_cast<std::uint32_t>(i + 1))
        << what << " #" << i;
}

}  // namespace

TEST(Session, CleanLineDeliversEverythingWithoutResending) {
  const Outcome o = run({}, 1000);
  expect_exactly_once(o.bridge_got, 1000, "commands");
  expect_exactly_once(o.host_got, 100, "answers");
  EXPECT_EQ(o.host.resent, 0u);
  EXPECT_EQ(o.host.timeouts, 0u);
  EXPECT_GT(o.bridge_datagrams, 990);
  // The round trip: a 6-byte frame out and its ack back, 2 ms latency each way, the
  // bridge's ack within a millisecond: ~6 ms.
  EXPECT_GE(o.host_srtt, 4);
  EXPECT_LE(o.host_srtt, 9);
}

TEST(Session, ByteLossBitErrorsBurstsAndStallsLoseNothing) {
  struct Case {
    const char* name;
    Faults f;
  };
  Faults loss;
  loss.byte_loss = 0.01;
  Faults bits;
  bits.bit_error = 0.001;
  Faults bursts;
  bursts.burst_every_ms = 700;
  Faults stalls;
  stalls.stall_every_ms = 1500;
  Faults all = loss;
  all.bit_error = 0.001;
  all.burst_every_ms = 900;
  all.stall_every_ms = 2300;
  for (const Case& c : {Case{"1% byte loss", loss}, Case{"0.1% bit errors", bits},
                        Case{"bursts of 50 lost bytes", bursts}, Case{"200-ms stalls", stalls},
                        Case{"all of them", all}}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Outcome o = run(c.f, 3000, 10, 2, seed);
      expect_exactly_once(o.bridge_got, 3000, c.name);
      expect_exactly_once(o.host_got, 300, c.name);
      EXPECT_GT(o.host.resent, 0u) << c.name << ": the faults must have cost something";
      EXPECT_EQ(o.bridge.delivered, 3000u) << c.name;
    }
  }
}

TEST(Session, RoundTripEstimateFollowsTheLine) {
  // 20 ms each way: the estimate must find ~40 ms, and the RTO stay above it.
  SessionConfig c;
  Side host(c), bridge(c);
  Line down({}, 1, 20), up({}, 2, 20);
  for (int now = 0; now < 5000; ++now) {
    if (now % 10 == 0) host.backlog.push_back(static_cast<std::uint32_t>(now / 10 + 1));
    host.pump(down, now);
    bridge.take(down, now);
    bridge.pump(up, now);
    host.take(up, now);
  }
  EXPECT_GE(host.session.srtt(), 38);
  EXPECT_LE(host.session.srtt(), 45);
  EXPECT_GT(host.session.rto(), host.session.srtt());
  EXPECT_EQ(host.session.counters().timeouts, 0u);
  // What the bridge took: all the host sent but what was still on its way.
  EXPECT_LE(bridge.got.size(), host.session.counters().sent);
  EXPECT_GE(bridge.got.size(), host.session.counters().sent - host.session.in_flight());
}

TEST(Session, TimeoutBacksOffAndResendsTheSameFrame) {
  Session s;
  const std::uint8_t p[2] = {0x15, 0};
  ASSERT_TRUE(s.send(p, 1));
  Frame f;
  ASSERT_TRUE(s.next_frame(0, f));
  EXPECT_EQ(f.kind, FrameKind::data);
  EXPECT_EQ(f.seq, 0);
  EXPECT_FALSE(s.next_frame(99, f));  // the initial RTO is 100 ms
  ASSERT_TRUE(s.next_frame(100, f));
  EXPECT_EQ(f.seq, 0);
  EXPECT_EQ(s.rto(), 200);
  EXPECT_FALSE(s.next_frame(299, f));
  ASSERT_TRUE(s.next_frame(300, f));
  EXPECT_EQ(s.rto(), 400);
  EXPECT_EQ(s.counters().resent, 2u);
  // Its acknowledgement gives no round-trip sample (Karn: which copy did it answer?), but it
  // is progress: the backoff ends (RFC 9002 6.2.1), the RTO is the initial one again.
  Frame ack;
  ack.kind = FrameKind::ack;
  ack.ack = 1;
  EXPECT_EQ(s.receive(ack, 310), Session::Event::none);
  EXPECT_EQ(s.in_flight(), 0);
  EXPECT_EQ(s.srtt(), 0);
  EXPECT_EQ(s.rto(), 100);
  ASSERT_TRUE(s.send(p, 1));
  ASSERT_TRUE(s.next_frame(320, f));
  ack.ack = 2;
  EXPECT_EQ(s.receive(ack, 332), Session::Event::none);
  EXPECT_EQ(s.srtt(), 12);
  EXPECT_EQ(s.rto(), 12 + 4 * 6);  // RFC 6298's first sample: SRTT = R, RTTVAR = R/2
}

TEST(Session, WindowBoundsWhatIsInFlight) {
  SessionConfig c;
  c.window = 3;
  Session s(c);
  const std::uint8_t p[1] = {0x15};
  EXPECT_TRUE(s.send(p, 1));
  EXPECT_TRUE(s.send(p, 1));
  EXPECT_TRUE(s.send(p, 1));
  EXPECT_FALSE(s.send(p, 1));
  EXPECT_EQ(s.free_slots(), 0);
  EXPECT_FALSE(s.send(p, 0));  // an empty message is no message
}

TEST(Session, DuplicatesAreAcknowledgedNotTakenAndGapsAreNaked) {
  Session rx;
  Frame d;
  d.kind = FrameKind::data;
  d.length = 1;
  d.payload[0] = 0x15;
  d.seq = 0;
  EXPECT_EQ(rx.receive(d, 0), Session::Event::data);
  EXPECT_EQ(rx.receive(d, 1), Session::Event::none);  // again: its ack was lost
  EXPECT_EQ(rx.counters().duplicates, 1u);
  Frame out;
  ASSERT_TRUE(rx.next_frame(2, out));
  EXPECT_EQ(out.kind, FrameKind::ack);
  EXPECT_EQ(out.ack, 1);
  d.seq = 2;  // 1 was lost
  EXPECT_EQ(rx.receive(d, 3), Session::Event::none);
  ASSERT_TRUE(rx.next_frame(3, out));
  EXPECT_EQ(out.kind, FrameKind::nak);
  EXPECT_EQ(out.ack, 1);
  d.seq = 3;  // the next behind the gap: no second nak within the RTO
  EXPECT_EQ(rx.receive(d, 4), Session::Event::none);
  EXPECT_FALSE(rx.next_frame(4, out));
  EXPECT_EQ(rx.counters().out_of_order, 2u);
  EXPECT_EQ(rx.counters().naks_sent, 1u);
}

TEST(Session, ResetAndAPeerOutOfStep) {
  Session a, b;
  const std::uint8_t p[1] = {0x15};
  Frame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(a.send(p, 1));
    ASSERT_TRUE(a.next_frame(static_cast<std::uint32_t>(i), f));
    ASSERT_EQ(b.receive(f, static_cast<std::uint32_t>(i)), Session::Event::data);
  }
  ASSERT_TRUE(b.next_frame(5, f));  // b acknowledges all three
  ASSERT_EQ(a.receive(f, 5), Session::Event::none);
  EXPECT_EQ(a.in_flight(), 0);
  // b restarts (a power cycle) and says so: a starts over too.
  ASSERT_TRUE(a.send(p, 1));
  ASSERT_TRUE(a.next_frame(6, f));
  b.restart();
  EXPECT_EQ(a.receive(b.reset_frame(), 7), Session::Event::reset);
  EXPECT_EQ(a.counters().dropped_by_reset, 1u);
  EXPECT_EQ(a.expected(), 0);
  EXPECT_EQ(a.in_flight(), 0);
  // Without the reset (it was lost), b's first ack tells a that it lost step.
  Session c;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(c.send(p, 1));
    ASSERT_TRUE(c.next_frame(static_cast<std::uint32_t>(i), f));
  }
  Frame ack;
  ack.kind = FrameKind::ack;
  ack.ack = 200;  // never sent
  EXPECT_EQ(c.receive(ack, 10), Session::Event::out_of_step);
  EXPECT_EQ(c.counters().stale_acks, 1u);
}
