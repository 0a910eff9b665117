// libFuzzer target: the wire protocol's frame decoder and message decoders on an arbitrary
// byte stream (what a noisy serial line or a confused peer sends). Nothing may crash or read
// out of bounds; every frame that comes out must survive encode → decode unchanged, and every
// message decoded from it must encode back to the same bytes.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "mmprint/protocol/frame_codec.hpp"
#include "mmprint/protocol/messages.hpp"

namespace {

using namespace mmprint::protocol;

template <class M>
void check_message(const Frame& f) {
  M m;
  if (!decode(f.payload, f.length, m)) return;
  std::uint8_t again[kMaxPayload];
  const std::size_t n = encode(m, again);
  if (n != f.length || std::memcmp(again, f.payload, n) != 0) std::abort();
}

void check(const Frame& f) {
  if (f.length > kMaxPayload) std::abort();
  std::uint8_t wire[kMaxFrame];
  const std::size_t n = encode_frame(f, wire);
  if (n != kFrameOverhead + f.length) std::abort();
  FrameDecoder d;
  bool got = false;
  for (std::size_t i = 0; i < n; ++i) got = d.push(wire[i]);
  const Frame& g = d.frame();
  if (!got || g.kind != f.kind || g.seq != f.seq || g.ack != f.ack || g.length != f.length ||
      std::memcmp(g.payload, f.payload, f.length) != 0)
    std::abort();
  check_message<Hello>(f);
  check_message<Identify>(f);
  check_message<SetBeta>(f);
  check_message<ResetEncoders>(f);
  check_message<Configure>(f);
  check_message<GetStatus>(f);
  check_message<EmergencyStop>(f);
  check_message<Heartbeat>(f);
  check_message<Encoders>(f);
  check_message<Status>(f);
  check_message<Error>(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameDecoder d;
  for (std::size_t i = 0; i < size; ++i)
    if (d.push(data[i])) check(d.frame());
  return 0;
}
