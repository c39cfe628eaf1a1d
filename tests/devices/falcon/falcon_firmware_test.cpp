#include "devices/falcon/falcon_firmware.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>

#include "devices/emulation/falcon_emulator.hpp"
#include "core/clock.hpp"

namespace falconry::devices {
namespace {

using ::testing::HasSubstr;

std::vector<std::uint8_t> test_image(std::size_t n = 8500) {
  std::vector<std::uint8_t> image(n);
  std::iota(image.begin(), image.end(), std::uint8_t{7});
  return image;
}

class FirmwareTest : public ::testing::Test {
 protected:
  FalconModel model;
  SimulatedClock clock;
  FalconEmulator emulator{model, clock};
  HandshakeOptions options;

  void SetUp() override { options.wake_attempts = 5; }
};

TEST_F(FirmwareTest, DownloadsTheImageByteForByte) {
  EXPECT_FALSE(firmware_running(emulator));
  const auto image = test_image();
  const Status s = download_firmware(emulator, image, options);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(emulator.image_bytes_received(), image.size());
  EXPECT_TRUE(emulator.firmware_running());
  EXPECT_TRUE(firmware_running(emulator));
}

TEST_F(FirmwareTest, AcceptsTheWakeReplyWithALeadingZero) {
  EmulatorOptions o;
  o.wake_reply_leading_zero = true;
  FalconEmulator quirky(model, clock, o);
  const Status s = download_firmware(quirky, test_image(), options);
  EXPECT_TRUE(s) << s.message();
}

TEST_F(FirmwareTest, ASlowBootloaderIsWokenByResendingNotByResetting) {
  EmulatorOptions o;
  o.bootloader_delay = std::chrono::milliseconds(70);  // longer than one reply timeout
  FalconEmulator slow(model, clock, o);
  const Status s = download_firmware(slow, test_image(), options);
  EXPECT_TRUE(s) << s.message();
}

TEST_F(FirmwareTest, AFlakyEchoIsRetriedWithAFreshDownload) {
  emulator.faults().corrupt_echo_at = 100;
  emulator.faults().corrupt_echo_once = true;
  const Status s = download_firmware(emulator, test_image(), options);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(emulator.image_bytes_received(), 8500u) << "the second download went through whole";
}

TEST_F(FirmwareTest, SilentBootloaderFailsStepThreeAfterTheRetries) {
  emulator.faults().silent_bootloader = true;
  const Nanos start = clock.now();
  const Status s = download_firmware(emulator, test_image(), options);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("firmware step 3"));
  EXPECT_THAT(s.message(), HasSubstr("after 5 attempts"));
  EXPECT_THAT(s.message(), HasSubstr("last reply: nothing"));
  EXPECT_THAT(s.message(), HasSubstr("Unplug"));
  // each attempt waited its reply timeout on the (simulated) clock
  EXPECT_GE(clock.now() - start, 5 * options.reply_timeout);
}

TEST_F(FirmwareTest, WrongSyncEchoFailsStepFiveAndShowsTheByte) {
  emulator.faults().wrong_sync_echo = true;
  const Status s = download_firmware(emulator, test_image(), options);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("firmware step 5"));
  EXPECT_THAT(s.message(), HasSubstr("expected 41, got 3F"));
}

TEST_F(FirmwareTest, CorruptEchoFailsStepSixAtTheRightByte) {
  emulator.faults().corrupt_echo_at = 4321;
  const Status s = download_firmware(emulator, test_image(), options);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("firmware step 6"));
  EXPECT_THAT(s.message(), HasSubstr("at byte 4321 of 8500"));
  EXPECT_THAT(s.message(), HasSubstr("(3 attempts)"));
}

TEST_F(FirmwareTest, AnImageThatDoesNotRunFailsTheFirstPacket) {
  emulator.faults().image_does_not_boot = true;
  const Status s = download_firmware(emulator, test_image(), options);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("firmware step 8"));
  EXPECT_THAT(s.message(), HasSubstr("really a Falcon firmware image"));
}

TEST_F(FirmwareTest, UnpluggedDeviceFailsAtTheFirstStep) {
  emulator.faults().unplugged = true;
  const Status s = download_firmware(emulator, test_image(), options);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("firmware step 1"));
  EXPECT_THAT(s.message(), HasSubstr("unplugged"));
}

// A failing USB control request names the step it belongs to.
TEST_F(FirmwareTest, FailedControlRequestsNameTheirStep) {
  struct Case {
    ControlRequest request;
    int occurrence;
    const char* step;
  };
  const Case cases[] = {
      {ControlRequest::purge, 1, "firmware step 1"},          {ControlRequest::latency_timer, 1, "firmware step 1"},
      {ControlRequest::baud_rate, 1, "firmware step 2"},      {ControlRequest::rts, 1, "firmware step 2"},
      {ControlRequest::dtr, 2, "firmware step 2"},            {ControlRequest::dtr, 3, "firmware step 4"},
      {ControlRequest::baud_rate, 2, "firmware step 4"},      {ControlRequest::latency_timer, 2, "firmware step 7"},
      {ControlRequest::baud_rate, 3, "firmware step 7"},      {ControlRequest::purge, 2, "firmware step 7"},
  };
  for (const Case& c : cases) {
    SimulatedClock local_clock;
    FalconEmulator device(model, local_clock);
    device.faults().failing_request = c.request;
    device.faults().occurrence = c.occurrence;
    const Status s = download_firmware(device, test_image(), options);
    ASSERT_FALSE(s) << c.step;
    EXPECT_THAT(s.message(), HasSubstr(c.step)) << s.message();
    EXPECT_THAT(s.message(), HasSubstr("LIBUSB_ERROR_PIPE"));
    // before step 7 the image never reached the device
    if (std::string(c.step) != "firmware step 7") {
      EXPECT_FALSE(device.firmware_running());
    }
  }
}

TEST_F(FirmwareTest, ShortReadsDoNotBreakTheHandshake) {
  emulator.faults().short_read_max = 3;
  const Status s = download_firmware(emulator, test_image(), options);
  EXPECT_TRUE(s) << s.message();
}

class FirmwareFileTest : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / (std::string("falconry_firmware_test_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path write(const char* name, std::size_t bytes) {
    const auto path = dir / name;
    std::ofstream(path, std::ios::binary) << std::string(bytes, 'x');
    return path;
  }
};

TEST_F(FirmwareFileTest, MissingFileSaysWhereToGetTheImage) {
  FirmwareImage image;
  const Status s = read_firmware_file(dir / "nvent_firmware.bin", image);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("does not exist"));
  EXPECT_THAT(s.message(), HasSubstr("--firmware FILE"));
  EXPECT_THAT(s.message(), HasSubstr("libnifalcon"));
  EXPECT_FALSE(read_firmware_file("", image));
  EXPECT_FALSE(read_firmware_file(dir, image));  // a folder
}

TEST_F(FirmwareFileTest, ImplausibleSizesAreRefused) {
  FirmwareImage image;
  const Status empty = read_firmware_file(write("empty.bin", 0), image);
  ASSERT_FALSE(empty);
  EXPECT_THAT(empty.message(), HasSubstr("has 0 bytes"));
  EXPECT_FALSE(read_firmware_file(write("huge.bin", 200000), image));
}

TEST_F(FirmwareFileTest, ReadsAnImage) {
  FirmwareImage image;
  const auto path = write("ok.bin", 8500);
  ASSERT_TRUE(read_firmware_file(path, image));
  EXPECT_EQ(image.bytes.size(), 8500u);
  EXPECT_EQ(image.bytes.front(), 'x');
  EXPECT_EQ(image.source, path.string());
}

}  // namespace
}  // namespace falconry::devices
