// libFuzzer target for the Falcon stream parser and codec: any byte stream, in
// any split, must only ever yield well-formed frames that decode and re-encode
// to the same bytes.
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DFALCONRY_FUZZ=ON
//   cmake --build build-fuzz --target falcon_parser_fuzz
//   build-fuzz/tests/falcon_parser_fuzz -max_total_time=60
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "devices/falcon/falcon_protocol.hpp"

using namespace falconry::devices;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // the first byte chooses how the stream is cut into reads
  const std::size_t chunk = data[0] % 24 + 1;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);

  FalconFrameParser reports(is_report_frame);
  FalconFrameParser commands(is_command_frame);
  std::size_t emitted = 0;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    const auto part = stream.subspan(at, std::min(chunk, stream.size() - at));
    reports.feed(part, [&](const FalconPacket& f) {
      const auto r = decode_report(f);
      if (!r || encode_report(*r) != f) std::abort();
      ++emitted;
    });
    commands.feed(part, [&](const FalconPacket& f) {
      const auto c = decode_command(f);
      if (!c || encode_command(*c) != f) std::abort();
    });
  }
  // every byte is either in a frame, discarded, or waiting in a partial frame
  if (emitted * kFalconPacketSize + reports.discarded_bytes() > stream.size()) std::abort();
  return 0;
}
