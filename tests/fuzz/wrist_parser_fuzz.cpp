// libFuzzer target for the wrist controller's stream parser and codec: any
// byte stream, in any split, must only ever yield frames of a known type and
// size whose CRC holds, that decode as their own type only, and that
// re-encode to the same bytes.
//   cmake --build build-fuzz --target wrist_parser_fuzz
//   build-fuzz/tests/wrist_parser_fuzz -max_total_time=60
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <algorithm>
#include <optional>
#include <span>

#include "devices/wrist/wrist_protocol.hpp"

using namespace falconry::devices;

namespace {

template <class Frame>
int round_trips(const std::optional<Frame>& decoded, const WristFrame& f) {
  if (!decoded) return 0;
  const WristFrame again = encode(*decoded);
  if (again.size != f.size || !std::equal(again.bytes.begin(), again.bytes.begin() + static_cast<std::ptrdiff_t>(f.size), f.bytes.begin()))
    std::abort();
  return 1;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = data[0] % 40 + 1;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  WristFrameParser parser;
  std::size_t framed = 0;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    parser.feed(stream.subspan(at, std::min(chunk, stream.size() - at)), [&](const WristFrame& f) {
      if (f.size < 4 || f.size != wrist_frame_size(f.bytes[3])) std::abort();
      const std::uint16_t crc = static_cast<std::uint16_t>(f.bytes[f.size - 2] | (f.bytes[f.size - 1] << 8));
      if (crc16_ccitt(f.view().first(f.size - 2)) != crc) std::abort();
      // a frame decodes as its own type or not at all, and never as two
      const int as = round_trips(decode_hello(f), f) + round_trips(decode_hello_reply(f), f) +
                     round_trips(decode_command(f), f) + round_trips(decode_state(f), f);
      if (as > 1) std::abort();
      framed += f.size;
    });
  }
  if (framed + parser.discarded_bytes() > stream.size()) std::abort();
  return 0;
}
