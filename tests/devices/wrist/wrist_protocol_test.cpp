#include "devices/wrist/wrist_protocol.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string_view>
#include <vector>

namespace falconry::devices {
namespace {

std::vector<WristFrame> parse(WristFrameParser& p, std::span<const std::uint8_t> bytes) {
  std::vector<WristFrame> out;
  p.feed(bytes, [&](const WristFrame& f) { out.push_back(f); });
  return out;
}

TEST(WristProtocol, CrcIsCcittFalse) {
  constexpr std::string_view check = "123456789";
  const std::vector<std::uint8_t> bytes(check.begin(), check.end());
  EXPECT_EQ(crc16_ccitt(bytes), 0x29B1);  // the standard check value
  EXPECT_EQ(crc16_ccitt({}), 0xFFFF);
}

TEST(WristProtocol, FramesRoundTripWithTheDocumentedLayout) {
  WristCommandFrame c{0x1234, true, false, {1500, -1500, 7}};
  const WristFrame f = encode(c);
  ASSERT_EQ(f.size, 15u);
  EXPECT_EQ(f.bytes[0], 'F');
  EXPECT_EQ(f.bytes[1], 'W');
  EXPECT_EQ(f.bytes[2], kWristProtocolVersion);
  EXPECT_EQ(f.bytes[3], 0x02);
  EXPECT_EQ(f.bytes[4], 0x34);  // little-endian sequence
  EXPECT_EQ(f.bytes[5], 0x12);
  EXPECT_EQ(f.bytes[6], 0x01);  // enable
  EXPECT_EQ(f.bytes[7] | (f.bytes[8] << 8), 1500);
  EXPECT_EQ(decode_command(f), c);

  WristStateFrame s{7, 0x1234, 123456789u, {-100000, 5, 2'000'000'000}, {-1, 1500, 0}, kWristFaultWatchdog};
  ASSERT_EQ(encode(s).size, 34u);
  EXPECT_EQ(decode_state(encode(s)), s);
  WristHello h{3, 5, 1000};
  EXPECT_EQ(decode_hello(encode(h)), h);
  WristHelloReply r{3, 1, 3, 2048, 1500, 0xDEADBEEF};
  ASSERT_EQ(encode(r).size, 20u);
  EXPECT_EQ(decode_hello_reply(encode(r)), r);
  // the wrong decoder refuses
  EXPECT_FALSE(decode_state(encode(c)));
  EXPECT_FALSE(decode_command(encode(s)));
}

TEST(WristProtocol, AnyFlippedBitIsCaughtByTheCrc) {
  const WristFrame good = encode(WristStateFrame{1, 2, 3, {4, 5, 6}, {7, 8, 9}, 0});
  for (std::size_t byte = 0; byte < good.size; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      WristFrame bad = good;
      bad.bytes[byte] ^= static_cast<std::uint8_t>(1 << bit);
      EXPECT_FALSE(decode_state(bad)) << byte << ":" << bit;
    }
  }
}

TEST(WristParser, ResynchronisesAfterGarbageAndCorruptFrames) {
  const WristFrame a = encode(WristStateFrame{1, 1, 0, {1, 2, 3}, {}, 0});
  const WristFrame b = encode(WristStateFrame{2, 2, 0, {4, 5, 6}, {}, 0});
  WristFrame broken = a;
  broken.bytes[10] ^= 0xFF;
  std::vector<std::uint8_t> stream = {'F', 0x00, 'W', 'F', 'W', 9, 0x82};  // garbage, a foreign version
  for (const WristFrame* f : std::initializer_list<const WristFrame*>{&broken, &a, &b}) {
    const auto v = f->view();
    stream.insert(stream.end(), v.begin(), v.end());
  }
  WristFrameParser parser;
  std::vector<WristFrame> got;
  for (std::size_t at = 0; at < stream.size(); at += 5) {
    auto part = parse(parser, std::span(stream).subspan(at, std::min<std::size_t>(5, stream.size() - at)));
    got.insert(got.end(), part.begin(), part.end());
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(decode_state(got[0])->seq, 1);
  EXPECT_EQ(decode_state(got[1])->seq, 2);
  EXPECT_EQ(parser.crc_errors(), 1u);
  EXPECT_EQ(parser.foreign_version(), 9);
}

// A frame cut short on the wire leaves a start that waits for a long frame's
// bytes; once its CRC fails, the frames that followed it must still come out
// whole, each at its own size (the fuzzer found them emitted at the wrong size).
TEST(WristParser, FramesAfterACutOneAreNotLost) {
  const WristFrame cut = encode(WristStateFrame{7, 7, 0, {1, 1, 1}, {}, 0});
  const WristFrame reply = encode(WristHelloReply{3, kWristProtocolVersion, 3, 2048, 1500, 42});
  const WristFrame next = encode(WristStateFrame{8, 8, 0, {2, 2, 2}, {}, 0});
  std::vector<std::uint8_t> stream(cut.bytes.begin(), cut.bytes.begin() + 10);  // its first 10 bytes only
  for (const WristFrame* f : {&reply, &next}) stream.insert(stream.end(), f->view().begin(), f->view().end());
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, stream.size()}) {
    WristFrameParser parser;
    std::vector<WristFrame> got;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
      auto part = parse(parser, std::span(stream).subspan(at, std::min(chunk, stream.size() - at)));
      got.insert(got.end(), part.begin(), part.end());
    }
    ASSERT_EQ(got.size(), 2u) << "reads of " << chunk;
    ASSERT_TRUE(decode_hello_reply(got[0]));
    EXPECT_EQ(decode_hello_reply(got[0])->firmware_id, 42u);
    ASSERT_TRUE(decode_state(got[1]));
    EXPECT_EQ(decode_state(got[1])->seq, 8);
    EXPECT_EQ(parser.discarded_bytes(), 10u);
  }
}

TEST(WristParser, SurvivesRandomBytes) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> stream;
    std::vector<WristStateFrame> sent;
    for (int k = 0; k < 30; ++k) {
      for (int g = static_cast<int>(rng() % 10); g > 0; --g) stream.push_back(static_cast<std::uint8_t>(rng()));
      WristStateFrame s{static_cast<std::uint16_t>(k), 0, static_cast<std::uint32_t>(rng()),
                        {static_cast<std::int32_t>(rng()), 0, 0}, {}, 0};
      sent.push_back(s);
      const WristFrame f = encode(s);
      stream.insert(stream.end(), f.view().begin(), f.view().end());
    }
    WristFrameParser parser;
    std::vector<WristStateFrame> got;
    parser.feed(stream, [&](const WristFrame& f) {
      if (auto s = decode_state(f)) got.push_back(*s);
    });
    // random garbage can, rarely, hide a frame start; never invent or reorder frames
    ASSERT_LE(got.size(), sent.size());
    EXPECT_GE(got.size(), sent.size() - 2);
    std::size_t j = 0;
    for (const auto& s : got) {
      while (j < sent.size() && !(sent[j] == s)) ++j;
      ASSERT_LT(j, sent.size()) << "a frame that was never sent";
    }
  }
}

}  // namespace
}  // namespace falconry::devices
