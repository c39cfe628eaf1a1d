#include "engine/recorder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include "core/image.hpp"
#include "tests/support/temp_path.hpp"

namespace falconry::engine {
namespace {

using ::testing::HasSubstr;
using falconry::testing::temp;

TEST(Recorder, WritesEveryRecordedRowBeforeStopReturns) {
  const auto path = temp("recorder_all.csv");
  Status s;
  Recorder r(path, {"t_s", "fx_N", "tick"}, s, 100);
  ASSERT_TRUE(s) << s.message();
  // a producer thread at full speed, as the haptic thread would be
  std::thread producer([&] {
    for (int i = 0; i < 50000; ++i) {
      HapticSnapshot snap;
      snap.tick = static_cast<std::uint64_t>(i);
      snap.t_s = i * 1e-3;
      snap.force_N = Vec3(0.5 * i, 0, 0);
      while (!r.try_record(snap)) std::this_thread::yield();  // more rows than the ring holds
    }
  });
  producer.join();
  ASSERT_TRUE(r.stop());
  EXPECT_EQ(r.written(), 50000u);
  EXPECT_EQ(r.kept().size(), 500u);
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "t_s,fx_N,tick");
  long rows = 0, last_tick = -1;
  bool ordered = true;
  while (std::getline(f, line)) {
    const long tick = std::stol(line.substr(line.rfind(',') + 1));
    if (tick != last_tick + 1) ordered = false;
    last_tick = tick;
    ++rows;
  }
  EXPECT_EQ(rows, 50000);
  EXPECT_TRUE(ordered);
  std::filesystem::remove(path);
}

TEST(Recorder, UnknownFieldsAndUnwritableFilesAreErrors) {
  Status s;
  Recorder bad_field(temp("recorder_bad.csv"), {"t_s", "warp_factor"}, s);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("warp_factor"));
  EXPECT_THAT(s.message(), HasSubstr("tool_x_m"));
  Recorder bad_path("/nonexistent-folder/x.csv", {}, s);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("cannot write"));
}

// a named pipe nobody reads would block the open (a run hung before its first
// row): the recorder, a results CSV and a PNG refuse it; with a reader, it is written
TEST(Recorder, ANamedPipeNobodyReadsIsRefusedNotWaitedOn) {
  const std::filesystem::path pipe = temp("recorder_pipe.csv");
  std::filesystem::remove(pipe);
  ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
  Status s;
  Recorder rec(pipe, {"t_s"}, s);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("is a named pipe that nothing reads"));
  const Status csv = write_csv(pipe, "a\n", 1, [](std::ostream& f, std::size_t) { f << "1\n"; });
  ASSERT_FALSE(csv);
  EXPECT_THAT(csv.message(), HasSubstr("nothing reads"));
  const Status png = write_png(pipe, Image{2, 2, std::vector<std::uint8_t>(12, 0)});
  ASSERT_FALSE(png);
  EXPECT_THAT(png.message(), HasSubstr("nothing reads"));
  // a reader at the other end: the rows go through
  std::string got;
  std::thread reader([&] {
    std::ifstream in(pipe);
    got.assign(std::istreambuf_iterator<char>(in), {});
  });
  // refused (and not opened) until the reader has the pipe open
  Status through = Status::error("not tried");
  for (int i = 0; i < 500 && !through; ++i) {
    through = write_csv(pipe, "a\n", 2, [](std::ostream& f, std::size_t k) { f << k << '\n'; });
    if (!through) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  reader.join();
  EXPECT_TRUE(through) << through.message();
  EXPECT_EQ(got, "a\n0\n1\n");
  std::filesystem::remove(pipe);
}

TEST(Recorder, AllFieldsHaveDistinctNames) {
  std::set<std::string> names;
  for (const auto& f : snapshot_fields()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  EXPECT_GT(names.size(), 40u);
}

TEST(Recorder, AWriteThatFailsMidRowLeavesOnlyWholeLinesAndSaysHowMany) {
  const auto cut = temp("recorder_cut.csv");
  std::ofstream(cut) << "t_s,tick\n0,0\n0.001,1\n0.0";
  EXPECT_EQ(keep_whole_lines(cut), 2u);
  std::ifstream in(cut);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "t_s,tick\n0,0\n0.001,1\n");
  std::filesystem::remove(cut);
  // a disk that is full from the start: the recorder says so, with the rows it holds
  Status s;
  Recorder full("/dev/full", {"t_s", "tick"}, s);
  ASSERT_TRUE(s) << s.message();
  HapticSnapshot snap;
  for (int k = 0; k < 20000; ++k) full.record(snap);
  const Status stopped = full.stop();
  ASSERT_FALSE(stopped);
  EXPECT_THAT(stopped.message(), HasSubstr("failed (No space left on device): it holds the first 0 of 20000 rows"));
  EXPECT_EQ(full.written(), 0u);
}

// a disk slower than the loop, made of a pipe nobody reads for a while: the
// real-time producer never waits, so the rows beyond the ring are lost, and
// stop() says how many
TEST(Recorder, ARealTimeProducerFasterThanItsDiskLosesRowsAndSaysHowMany) {
  const auto fifo = temp("recorder_fifo.csv");
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::atomic<bool> produced{false};
  std::size_t lines = 0;
  std::thread reader([&] {
    std::ifstream in(fifo);  // opens when the recorder does
    while (!produced.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::string line;
    while (std::getline(in, line)) ++lines;
  });
  Status s;
  {
    Recorder r(fifo, {"t_s", "tick"}, s);
    ASSERT_TRUE(s) << s.message();
    HapticSnapshot snap;
    std::size_t refused = 0;
    for (std::uint64_t k = 0; k < 100000; ++k) {
      snap.tick = k;
      refused += !r.record(snap);
    }
    produced = true;
    const Status stopped = r.stop();
    EXPECT_GT(refused, 50000u) << "the ring holds " << Recorder::kRingRows << " rows";
    EXPECT_EQ(r.dropped(), refused);
    ASSERT_FALSE(stopped);
    EXPECT_THAT(stopped.message(), HasSubstr(std::to_string(refused) + " of 100000"));
    EXPECT_EQ(r.written() + r.dropped(), 100000u);
    reader.join();
    EXPECT_EQ(lines, r.written() + 1) << "the header and every row written";
  }
  std::filesystem::remove(fifo);
}

}  // namespace
}  // namespace falconry::engine
