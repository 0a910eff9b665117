// The wire protocol's codec: the CRC against its published check value, frames and messages
// round trip, and every fault a serial line makes — a flipped bit, a lost or added byte, a
// cut frame, noise, a frame run on without its end — costs the bad frame and nothing else.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "mmprint/protocol/crc16.hpp"
#include "mmprint/protocol/frame_codec.hpp"
#include "mmprint/protocol/messages.hpp"

using namespace mmprint::protocol;

namespace {

std::vector<std::uint8_t> wire(const Frame& f) {
  std::vector<std::uint8_t> out(kMaxFrame);
  out.resize(encode_frame(f, out.data()));
  return out;
}

Frame data_frame(std::uint8_t seq, std::uint8_t ack, std::vector<std::uint8_t> payload) {
  Frame f;
  f.kind = FrameKind::data;
  f.seq = seq;
  f.ack = ack;
  f.length = static_cast<std::uint8_t>(payload.size());
  if (!payload.empty()) std::memcpy(f.payload, payload.data(), payload.size());
  return f;
}

bool same(const Frame& a, const Frame& b) {
  return a.kind == b.kind && a.seq == b.seq && a.ack == b.ack && a.length == b.length &&
         std::memcmp(a.payload, b.payload, a.length) == 0;
}

// Feeds bytes; the frames they complete.
std::vector<Frame> feed(FrameDecoder& d, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> out;
  for (const std::uint8_t b : bytes)
    if (d.push(b)) out.push_back(d.frame());
  return out;
}

}  // namespace

TEST(Crc16, PublishedCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t*>(check), 9), 0x29B1);
  EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);  // the initial value
}

TEST(Crc16, MessageFollowedByItsCrcLeavesNoRemainder) {
  // An unreflected CRC without final XOR: the data with its CRC appended (big-endian) divides
  // by the polynomial, from any initial register state — a property of the algorithm, not of
  // this implementation's constants.
  std::mt19937 rng(7);
  for (int n = 0; n < 64; ++n) {
    std::vector<std::uint8_t> d(static_cast<std::size_t>(n));
    for (auto& b : d) b = static_cast<std::uint8_t>(rng());
    const std::uint16_t c = crc16(d.data(), d.size());
    d.push_back(static_cast<std::uint8_t>(c >> 8));
    d.push_back(static_cast<std::uint8_t>(c & 0xFF));
    EXPECT_EQ(crc16(d.data(), d.size()), 0) << n;
  }
}

TEST(FrameCodec, RoundTripsEveryKindAndLength) {
  std::mt19937 rng(11);
  FrameDecoder d;
  int frames = 0;
  for (int length = 0; length <= kMaxPayload; ++length) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<std::uint8_t> p(static_cast<std::size_t>(length));
      // Zeros and 0xFF runs are the bytes COBS has to work for.
      for (auto& b : p)
        b = trial % 3 == 0 ? 0 : trial % 3 == 1 ? 0xFF : static_cast<std::uint8_t>(rng());
      Frame f = data_frame(static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()), p);
      if (trial % 5 == 4) {
        f.kind = FrameKind::datagram;
        f.seq = 0;
      }
      const std::vector<std::uint8_t> w = wire(f);
      ASSERT_EQ(w.size(), kFrameOverhead + static_cast<std::size_t>(length));
      for (std::size_t i = 0; i + 1 < w.size(); ++i)
        ASSERT_NE(w[i], 0) << "a 0x00 inside the frame";
      ASSERT_EQ(w.back(), 0);
      const std::vector<Frame> got = feed(d, w);
      ASSERT_EQ(got.size(), 1u);
      EXPECT_TRUE(same(got[0], f)) << "length " << length;
      ++frames;
    }
  }
  for (const FrameKind k : {FrameKind::ack, FrameKind::nak, FrameKind::reset}) {
    Frame f;
    f.kind = k;
    f.ack = 200;
    const std::vector<Frame> got = feed(d, wire(f));
    ASSERT_EQ(got.size(), 1u);
    EXPECT_TRUE(same(got[0], f));
    ++frames;
  }
  EXPECT_EQ(d.counters().frames, static_cast<std::uint32_t>(frames));
  EXPECT_EQ(d.counters().bad_crc + d.counters().malformed + d.counters().overlong, 0u);
}

TEST(FrameCodec, RefusesAPayloadTooLong) {
  Frame f;
  f.kind = FrameKind::data;
  f.length = kMaxPayload + 1;
  std::uint8_t out[2 * kMaxFrame];
  EXPECT_EQ(encode_frame(f, out), 0u);
}

TEST(FrameCodec, EveryFlippedBitIsCaughtAndTheNextFrameStillArrives) {
  const Frame f = data_frame(5, 9, {0x10, 128, 128, 0, 255, 7});
  const Frame next = data_frame(6, 9, {0x10, 1, 2, 3, 4, 5});
  const std::vector<std::uint8_t> w = wire(f), w_next = wire(next);
  for (std::size_t byte = 0; byte < w.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      FrameDecoder d;
      std::vector<std::uint8_t> bad = w;
      bad[byte] = static_cast<std::uint8_t>(bad[byte] ^ (1u << bit));
      bad.insert(bad.end(), w_next.begin(), w_next.end());
      const std::vector<Frame> got = feed(d, bad);
      // The corrupted frame never comes out; the good one after it always does. (A flip that
      // turns the final 0x00 into data merges both into one overlong or bad frame: then the
      // good one is lost too, which the sequence numbers make up for — but never a bad one
      // accepted.)
      for (const Frame& g : got) EXPECT_TRUE(same(g, next)) << "byte " << byte << " bit " << bit;
      if (byte + 1 < w.size()) {
        ASSERT_EQ(got.size(), 1u) << "byte " << byte << " bit " << bit;
        EXPECT_GE(d.counters().bad_crc + d.counters().malformed, 1u);
      }
    }
  }
}

TEST(FrameCodec, LostAndAddedBytesCostOneFrame) {
  const Frame a = data_frame(1, 0, {0x10, 120, 130, 128, 129, 128});
  const Frame b = data_frame(2, 0, {0x13});
  const std::vector<std::uint8_t> wa = wire(a), wb = wire(b);
  for (std::size_t drop = 0; drop + 1 < wa.size(); ++drop) {
    FrameDecoder d;
    std::vector<std::uint8_t> s = wa;
    s.erase(s.begin() + static_cast<std::ptrdiff_t>(drop));
    s.insert(s.end(), wb.begin(), wb.end());
    const std::vector<Frame> got = feed(d, s);
    ASSERT_EQ(got.size(), 1u) << "dropped byte " << drop;
    EXPECT_TRUE(same(got[0], b));
  }
  for (std::size_t at = 0; at + 1 < wa.size(); ++at) {
    FrameDecoder d;
    std::vector<std::uint8_t> s = wa;
    s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), 0x55);
    s.insert(s.end(), wb.begin(), wb.end());
    const std::vector<Frame> got = feed(d, s);
    ASSERT_EQ(got.size(), 1u) << "added byte at " << at;
    EXPECT_TRUE(same(got[0], b));
  }
}

TEST(FrameCodec, NoiseAndOverlongRunsAreDroppedThenFramesFlowAgain) {
  std::mt19937 rng(3);
  FrameDecoder d;
  std::vector<std::uint8_t> noise(100000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  noise.push_back(0);  // what a sender puts first after a connect: the end of any partial frame
  EXPECT_TRUE(feed(d, noise).empty());
  EXPECT_EQ(d.counters().frames, 0u);
  EXPECT_GT(d.counters().bad_crc + d.counters().malformed + d.counters().overlong, 300u);
  // A frame cut off mid-way runs into the next one: both cost, then all is well.
  const Frame f = data_frame(3, 4, {0x11});
  std::vector<std::uint8_t> w = wire(f);
  std::vector<std::uint8_t> s(w.begin(), w.end() - 3);
  s.push_back(0);  // the rest lost, an end seen
  s.insert(s.end(), w.begin(), w.end());
  std::vector<std::uint8_t> run(200, 0x42);  // no end for far longer than a frame
  s.insert(s.end(), run.begin(), run.end());
  s.push_back(0);
  s.insert(s.end(), w.begin(), w.end());
  const std::uint32_t overlong = d.counters().overlong;
  const std::vector<Frame> got = feed(d, s);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(same(got[0], f));
  EXPECT_TRUE(same(got[1], f));
  EXPECT_EQ(d.counters().overlong, overlong + 1);
}

namespace {

// A raw frame (CRC included) as it goes on the wire, built by hand: COBS, then the 0x00.
std::vector<std::uint8_t> cobs_on_the_wire(const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> out(1);
  std::size_t code_at = 0;
  std::uint8_t code = 1;
  for (const std::uint8_t b : raw) {
    if (b == 0) {
      out[code_at] = code;
      code_at = out.size();
      out.push_back(0);
      code = 1;
    } else {
      out.push_back(b);
      ++code;
    }
  }
  out[code_at] = code;
  out.push_back(0);
  return out;
}

}  // namespace

TEST(FrameCodec, ControlFramesCarryNoPayloadOrSequence) {
  // Built by hand (the encoder would not write them): an ack with a payload, a datagram with
  // a sequence number, an unknown kind, a wrong length. Each is refused as malformed.
  const auto raw_frame = [](std::vector<std::uint8_t> raw) {
    const std::uint16_t c = crc16(raw.data(), raw.size());
    raw.push_back(static_cast<std::uint8_t>(c >> 8));
    raw.push_back(static_cast<std::uint8_t>(c & 0xFF));
    return cobs_on_the_wire(raw);
  };
  // ctrl = kind << 5 | length: an ack with a payload, a datagram with a sequence number, kind
  // 7, a data frame whose ctrl says 2 bytes but carries 1, an ack with a sequence number, a
  // reset with a payload.
  for (const auto& raw : std::vector<std::vector<std::uint8_t>>{{0x61, 0, 1, 0x42},
                                                                {0x41, 7, 1, 0x90},
                                                                {0xE0, 0, 0},
                                                                {0x22, 1, 0, 0x10},
                                                                {0x60, 7, 1},
                                                                {0xA1, 3, 0, 0x42}}) {
    FrameDecoder d;
    EXPECT_TRUE(feed(d, raw_frame(raw)).empty());
    EXPECT_EQ(d.counters().malformed, 1u);
  }
  FrameDecoder d;  // the same construction accepts a proper one, and a reset's number
  EXPECT_EQ(feed(d, raw_frame({0x21, 7, 1, 0x15})).size(), 1u);
  const std::vector<Frame> reset = feed(d, raw_frame({0xA0, 9, 0}));
  ASSERT_EQ(reset.size(), 1u);
  EXPECT_EQ(reset[0].kind, FrameKind::reset);
  EXPECT_EQ(reset[0].seq, 9);
}

TEST(FrameCodec, ALostTrailingZeroIsRefusedWhereTheCrcCannotSeeIt) {
  // A frame whose CRC register stands at 0 after its last payload byte: the CRC is 0x0000,
  // and a CRC register at 0 stays 0 through more zeros — so with the set_beta's two zero
  // bytes at the end (extruder 0), losing one of them keeps the CRC right. Only the length in
  // ctrl refuses it. (Found by the faulty-line test: a command refused as malformed.)
  std::vector<std::uint8_t> raw;
  bool found = false;
  for (int v = 0; v < 65536 && !found; ++v) {
    raw = {static_cast<std::uint8_t>(static_cast<int>(FrameKind::data) << 5 | 8),
           1,
           0,
           0x10,
           static_cast<std::uint8_t>(v & 0xFF),
           static_cast<std::uint8_t>(v >> 8),
           129,
           130,
           131,
           0,
           0};
    found = crc16(raw.data(), raw.size()) == 0;
  }
  ASSERT_TRUE(found) << "no such frame among 65 536";
  std::vector<std::uint8_t> whole = raw;
  whole.push_back(0);  // the CRC, 0x0000
  whole.push_back(0);
  FrameDecoder d;
  ASSERT_EQ(feed(d, cobs_on_the_wire(whole)).size(), 1u);
  std::vector<std::uint8_t> short_one = whole;
  short_one.erase(short_one.begin() + 10);  // the last payload zero lost
  ASSERT_EQ(crc16(short_one.data(), short_one.size() - 2), 0) << "the CRC alone would pass it";
  EXPECT_TRUE(feed(d, cobs_on_the_wire(short_one)).empty());
  EXPECT_EQ(d.counters().malformed, 1u);
}

TEST(FrameCodec, SequenceArithmeticWraps) {
  EXPECT_EQ(seq_distance(250, 4), 10);
  EXPECT_EQ(seq_distance(4, 4), 0);
  EXPECT_EQ(seq_distance(5, 4), 255);
}

namespace {

template <class M>
std::vector<std::uint8_t> bytes_of(const M& m) {
  std::vector<std::uint8_t> out(kMaxPayload);
  out.resize(encode(m, out.data()));
  return out;
}

}  // namespace

TEST(Messages, RoundTripWithTheirSizes) {
  SetBeta b;
  const std::uint8_t beta[5] = {0, 127, 128, 129, 255};
  std::memcpy(b.beta, beta, 5);
  b.extruder = 64302;  // a running total, mod 65 536
  auto w = bytes_of(b);
  EXPECT_EQ(w.size(), 8u);
  SetBeta b2;
  ASSERT_TRUE(decode(w.data(), w.size(), b2));
  EXPECT_EQ(std::memcmp(b2.beta, beta, 5), 0);
  EXPECT_EQ(b2.extruder, 64302);
  EXPECT_TRUE(b2.has_extruder);
  // The five bytes alone (a host without a print head): the extruder stands.
  SetBeta b3;
  b3.extruder = 77;
  ASSERT_TRUE(decode(w.data(), 6, b3));
  EXPECT_FALSE(b3.has_extruder);
  EXPECT_EQ(b3.extruder, 0);
  EXPECT_FALSE(decode(w.data(), 7, b3));
  EXPECT_EQ(bytes_of(b3).size(), 6u);  // and so it is written
  for (const std::uint16_t total : {std::uint16_t{0}, std::uint16_t{65535}}) {
    b.extruder = total;
    w = bytes_of(b);
    ASSERT_TRUE(decode(w.data(), w.size(), b2));
    EXPECT_EQ(b2.extruder, total);
  }

  Encoders e;
  e.time_ms = 65535;
  e.applied = 4321;
  const std::int16_t counts[5] = {-32768, -1, 0, 1, 32767};
  std::memcpy(e.counts, counts, sizeof counts);
  w = bytes_of(e);
  EXPECT_EQ(w.size(), 15u);
  EXPECT_EQ(w[1], 0xFF);  // little-endian
  EXPECT_EQ(w[3], 4321 & 0xFF);
  Encoders e2;
  ASSERT_TRUE(decode(w.data(), w.size(), e2));
  EXPECT_EQ(e2.time_ms, 65535);
  EXPECT_EQ(e2.applied, 4321);
  EXPECT_EQ(std::memcmp(e2.counts, counts, sizeof counts), 0);

  Status s;
  s.battery_dv[0] = 126;
  s.current_da[4] = 31;
  s.flags = kWatchdogStop | kResetPowerOn;
  s.bad_frames = 513;
  s.commands = 0xDEADBEEF;
  w = bytes_of(s);
  EXPECT_EQ(w.size(), 17u);
  Status s2;
  ASSERT_TRUE(decode(w.data(), w.size(), s2));
  EXPECT_EQ(s2.battery_dv[0], 126);
  EXPECT_EQ(s2.current_da[4], 31);
  EXPECT_EQ(s2.flags, kWatchdogStop | kResetPowerOn);
  EXPECT_EQ(s2.bad_frames, 513);
  EXPECT_EQ(s2.commands, 0xDEADBEEFu);

  Configure c;
  c.mode = 1;
  c.acceleration = 3;
  c.regulation = false;
  c.md25_timeout = true;
  c.watchdog_ms = 250;
  w = bytes_of(c);
  EXPECT_EQ(w.size(), 6u);
  Configure c2;
  ASSERT_TRUE(decode(w.data(), w.size(), c2));
  EXPECT_EQ(c2.mode, 1);
  EXPECT_EQ(c2.acceleration, 3);
  EXPECT_FALSE(c2.regulation);
  EXPECT_TRUE(c2.md25_timeout);
  EXPECT_EQ(c2.watchdog_ms, 250);

  Identify id;
  id.firmware[0] = 1;
  id.firmware[2] = 4;
  id.boards_found = 0b101;
  id.watchdog_ms = 200;
  w = bytes_of(id);
  EXPECT_EQ(w.size(), 8u);
  Identify id2;
  ASSERT_TRUE(decode(w.data(), w.size(), id2));
  EXPECT_EQ(id2.firmware[2], 4);
  EXPECT_EQ(id2.boards_found, 0b101);

  Error er;
  er.code = ErrorCode::bus_error;
  er.about = static_cast<std::uint8_t>(MessageId::set_beta);
  er.detail = 2;
  w = bytes_of(er);
  Error er2;
  ASSERT_TRUE(decode(w.data(), w.size(), er2));
  EXPECT_EQ(er2.code, ErrorCode::bus_error);
  EXPECT_EQ(er2.detail, 2);

  for (const auto& one : {bytes_of(ResetEncoders{}), bytes_of(GetStatus{}),
                          bytes_of(EmergencyStop{}), bytes_of(Heartbeat{}), bytes_of(Hello{})})
    EXPECT_LE(one.size(), 2u);
  // Every message fits a frame, with room for the print head's to come.
  for (const std::size_t n : {bytes_of(b).size(), bytes_of(e).size(), bytes_of(s).size()})
    EXPECT_LE(n, kMaxPayload);
}

TEST(Messages, WrongSizeIdOrValueIsRefused) {
  Configure c;
  auto w = bytes_of(c);
  Configure out;
  EXPECT_FALSE(decode(w.data(), w.size() - 1, out));  // short
  w.push_back(0);
  EXPECT_FALSE(decode(w.data(), w.size(), out));  // long
  w.pop_back();
  for (const auto& bad : {std::pair<int, int>{1, 2},     // mode 2
                          std::pair<int, int>{2, 0},     // acceleration 0
                          std::pair<int, int>{2, 11},    // acceleration 11
                          std::pair<int, int>{3, 4}}) {  // a reserved flag
    auto v = w;
    v[static_cast<std::size_t>(bad.first)] = static_cast<std::uint8_t>(bad.second);
    EXPECT_FALSE(decode(v.data(), v.size(), out)) << bad.first << "=" << bad.second;
  }
  auto v = w;
  v[4] = 10;  // watchdog 10 ms: below 20
  v[5] = 0;
  EXPECT_FALSE(decode(v.data(), v.size(), out));
  SetBeta b;
  auto wb = bytes_of(b);
  EXPECT_FALSE(decode(wb.data(), wb.size(), out));  // another id
  wb[0] = static_cast<std::uint8_t>(MessageId::encoders);
  SetBeta b2;
  EXPECT_FALSE(decode(wb.data(), wb.size(), b2));
  EXPECT_FALSE(decode(wb.data(), 0, b2));
}

TEST(FrameCodec, DecodesFramesWrittenByAnIndependentEncoder) {
  // fuzz/corpus/frame/*.bin were written by a separate Python implementation of
  // docs/protocol.md (fuzz/make_frame_corpus.py: COBS, ctrl's kind and length,
  // CRC-16/CCITT-FALSE): the two readings of the document agree.
  const auto read = [](const char* name) {
    const std::string path = std::string(MMPRINT_SOURCE_DIR) + "/fuzz/corpus/frame/" + name;
    FILE* f = std::fopen(path.c_str(), "rb");
    std::vector<std::uint8_t> out;
    if (!f) return out;
    for (int c; (c = std::fgetc(f)) != EOF;) out.push_back(static_cast<std::uint8_t>(c));
    std::fclose(f);
    return out;
  };
  FrameDecoder d;
  std::vector<Frame> got = feed(d, read("set_beta.bin"));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(same(got[0], data_frame(1, 0, {0x10, 128, 128, 0, 255, 129, 0xA3, 0x03})));
  SetBeta b;
  ASSERT_TRUE(decode(got[0].payload, got[0].length, b));
  EXPECT_EQ(b.beta[3], 255);
  EXPECT_EQ(b.extruder, 931);
  got = feed(d, read("acks.bin"));
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].kind, FrameKind::ack);
  EXPECT_EQ(got[0].ack, 5);
  EXPECT_EQ(got[1].kind, FrameKind::nak);
  EXPECT_EQ(got[2].kind, FrameKind::reset);
  EXPECT_EQ(got[2].seq, 0);
  EXPECT_EQ(got[3].kind, FrameKind::reset);
  EXPECT_EQ(got[3].seq, 7);
  got = feed(d, read("encoders.bin"));
  ASSERT_EQ(got.size(), 1u);
  Encoders e;
  ASSERT_TRUE(decode(got[0].payload, got[0].length, e));
  EXPECT_EQ(e.time_ms, 16);
  EXPECT_EQ(e.applied, 1);
  EXPECT_EQ(e.counts[1], -1);
  EXPECT_EQ(e.counts[4], -32768);
  got = feed(d, read("hello_identify.bin"));
  ASSERT_EQ(got.size(), 2u);
  Hello hello;
  ASSERT_TRUE(decode(got[0].payload, got[0].length, hello));
  EXPECT_EQ(hello.protocol_version, kProtocolVersion);
  Identify id;
  ASSERT_TRUE(decode(got[1].payload, got[1].length, id));
  EXPECT_EQ(id.protocol_version, kProtocolVersion);
  EXPECT_EQ(id.boards_found, 7);
  EXPECT_EQ(id.watchdog_ms, 200);
}
