#include "devices/falcon/falcon_protocol.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace falconry::devices {
namespace {

std::vector<FalconReport> parse_reports(FalconFrameParser& parser, std::span<const std::uint8_t> bytes) {
  std::vector<FalconReport> out;
  parser.feed(bytes, [&](const FalconPacket& f) {
    auto r = decode_report(f);
    ASSERT_TRUE(r.has_value());
    out.push_back(*r);
  });
  return out;
}

TEST(FalconProtocol, CommandBytesAreNibblesPlus0x41LeastSignificantFirst) {
  FalconCommand c;
  c.motor = {0x1234, -1, 0};
  c.leds = kLedRed | kLedGreen;
  c.homing = true;
  const FalconPacket p = encode_command(c);
  const FalconPacket expected = {'<',  0x45, 0x44, 0x43, 0x42,  // 0x1234: 4 3 2 1
                                 0x50, 0x50, 0x50, 0x50,        // 0xFFFF
                                 0x41, 0x41, 0x41, 0x41,        // 0
                                 static_cast<std::uint8_t>(0x41 + 0x0B), 'A', '>'};
  EXPECT_EQ(p, expected);
}

TEST(FalconProtocol, ReportFlagsCarryButtonsAndHomedBits) {
  FalconReport r;
  r.encoder = {-300, 0, 1200};
  r.buttons = 0x05;
  r.homed = {true, false, true};
  const FalconPacket p = encode_report(r);
  EXPECT_EQ(p[13], 0x41 + 0x05 + 0x10 + 0x40);
  EXPECT_EQ(decode_report(p), r);
}

TEST(FalconProtocol, RoundTripsEveryValueRange) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> v(-32768, 32767);
  for (int n = 0; n < 20000; ++n) {
    FalconCommand c;
    FalconReport r;
    for (int i = 0; i < 3; ++i) {
      c.motor[i] = static_cast<std::int16_t>(v(rng));
      r.encoder[i] = static_cast<std::int16_t>(v(rng));
      r.homed[i] = (rng() & 1) != 0;
    }
    c.leds = static_cast<std::uint8_t>(rng() & 0x0E);
    c.homing = (rng() & 1) != 0;
    r.buttons = static_cast<std::uint8_t>(rng() & 0x0F);
    ASSERT_EQ(decode_command(encode_command(c)), c);
    ASSERT_EQ(decode_report(encode_report(r)), r);
  }
}

TEST(FalconProtocol, DecodersRejectMalformedPackets) {
  const FalconPacket good = encode_report(FalconReport{});
  for (std::size_t i = 0; i < kFalconPacketSize; ++i) {
    FalconPacket bad = good;
    bad[i] = 0x00;
    EXPECT_FALSE(decode_report(bad).has_value()) << "byte " << i;
  }
  FalconPacket out_of_range = good;
  out_of_range[5] = 0x51;  // nibble 16
  EXPECT_FALSE(decode_report(out_of_range));
  // a report's flag byte is not a valid command (homed bits are not command flags)
  FalconReport homed;
  homed.homed = {true, true, true};
  EXPECT_FALSE(decode_command(encode_report(homed)));
}

TEST(FalconParser, ReassemblesFramesSplitAcrossReads) {
  std::vector<std::uint8_t> stream;
  std::vector<FalconReport> sent;
  for (int k = 0; k < 50; ++k) {
    FalconReport r;
    r.encoder = {static_cast<std::int16_t>(k), static_cast<std::int16_t>(-k), static_cast<std::int16_t>(k * 100)};
    sent.push_back(r);
    const FalconPacket p = encode_report(r);
    stream.insert(stream.end(), p.begin(), p.end());
  }
  FalconFrameParser parser(is_report_frame);
  std::vector<FalconReport> got;
  // reads of 1, 2, 3, ... bytes
  std::size_t at = 0, len = 1;
  while (at < stream.size()) {
    const std::size_t n = std::min(len++ % 23 + 1, stream.size() - at);
    auto part = parse_reports(parser, std::span(stream).subspan(at, n));
    got.insert(got.end(), part.begin(), part.end());
    at += n;
  }
  EXPECT_EQ(got, sent);
  EXPECT_EQ(parser.discarded_bytes(), 0u);
}

TEST(FalconParser, ResynchronisesAfterGarbageAndBrokenFrames) {
  FalconReport a, b;
  a.encoder = {1, 2, 3};
  b.encoder = {-4, -5, -6};
  const FalconPacket pa = encode_report(a), pb = encode_report(b);
  std::vector<std::uint8_t> stream = {0x00, 0xFF, '>', 'A', 0x13};  // leading garbage
  stream.insert(stream.end(), pa.begin(), pa.begin() + 9);            // a broken frame...
  stream.insert(stream.end(), pb.begin(), pb.end());                  // ...cut by a whole one
  stream.insert(stream.end(), {'<', 'A', 'B'});                       // a start that goes nowhere
  stream.insert(stream.end(), pa.begin(), pa.end());
  FalconFrameParser parser(is_report_frame);
  const auto got = parse_reports(parser, stream);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], b);
  EXPECT_EQ(got[1], a);
  EXPECT_GE(parser.resyncs(), 2u);
  EXPECT_EQ(parser.discarded_bytes(), 5u + 9u + 3u);
}

// Bounded random input: whatever arrives, the parser emits only well-formed
// frames, and every real frame separated by garbage is recovered.
TEST(FalconParser, SurvivesRandomBytes) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> stream;
    std::vector<FalconReport> sent;
    for (int k = 0; k < 40; ++k) {
      const int garbage = static_cast<int>(rng() % 12);
      for (int g = 0; g < garbage; ++g) {
        std::uint8_t byte = static_cast<std::uint8_t>(rng());
        if (byte == '<') byte = 0x00;  // garbage with a '<' could start a fake frame; tested below
        stream.push_back(byte);
      }
      FalconReport r;
      for (auto& e : r.encoder) e = static_cast<std::int16_t>(rng());
      r.buttons = static_cast<std::uint8_t>(rng() & 0x0F);
      sent.push_back(r);
      const FalconPacket p = encode_report(r);
      stream.insert(stream.end(), p.begin(), p.end());
    }
    FalconFrameParser parser(is_report_frame);
    std::vector<FalconReport> got;
    for (std::size_t at = 0; at < stream.size();) {
      const std::size_t n = std::min<std::size_t>(rng() % 40 + 1, stream.size() - at);
      auto part = parse_reports(parser, std::span(stream).subspan(at, n));
      got.insert(got.end(), part.begin(), part.end());
      at += n;
    }
    ASSERT_EQ(got, sent) << "trial " << trial;
  }
  // pure noise, '<' included: nothing crashes and every emitted frame is valid
  FalconFrameParser parser(is_report_frame);
  std::vector<std::uint8_t> noise(200000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng() % 3 == 0 ? 0x41 + rng() % 16 : rng());
  std::size_t frames = 0;
  parser.feed(noise, [&](const FalconPacket& f) {
    EXPECT_TRUE(is_report_frame(f));
    ++frames;
  });
  EXPECT_EQ(parser.frames(), frames);
}

}  // namespace
}  // namespace falconry::devices
