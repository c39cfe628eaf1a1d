#include "engine/loop_statistics.hpp"

#include <gtest/gtest.h>

namespace falconry::engine {
namespace {

using std::chrono::microseconds;

TEST(DurationHistogram, QuantilesOfAKnownSequence) {
  DurationHistogram h;
  // 1..1000 us, one each
  for (int us = 1; us <= 1000; ++us) h.add(microseconds(us) - Nanos{1});
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.quantile(0.5), microseconds(500));
  EXPECT_EQ(h.quantile(0.99), microseconds(990));
  EXPECT_EQ(h.quantile(0.999), microseconds(999));
  EXPECT_EQ(h.max(), microseconds(1000) - Nanos{1});
  EXPECT_EQ(h.quantile(1.0), h.max());
}

TEST(DurationHistogram, VeryLongDurationsKeepTheirExactMaximum) {
  DurationHistogram h;
  h.add(microseconds(10));
  h.add(std::chrono::milliseconds(50));
  EXPECT_EQ(h.quantile(1.0), std::chrono::milliseconds(50));
  EXPECT_EQ(h.quantile(0.5), microseconds(11));
}

TEST(LoopStatistics, PeriodErrorsAndRateFromKnownStarts) {
  LoopStatistics s(microseconds(1000));
  // starts: 0, 1000, 2010, 2990, 4000, ... with compute 100 us, one tick of 1200 us compute
  const long starts[] = {0, 1000, 2010, 2990, 4000, 5000, 6000, 7000, 8000, 9000, 10000};
  for (int k = 0; k < 11; ++k) {
    const Nanos start = microseconds(starts[k]);
    const Nanos deadline = microseconds(1000 * k);
    s.record(deadline, start, microseconds(k == 6 ? 1200 : 100));
  }
  const LoopSummary sum = s.summary();
  EXPECT_EQ(sum.ticks, 11u);
  EXPECT_DOUBLE_EQ(sum.elapsed_s, 0.010);
  EXPECT_DOUBLE_EQ(sum.achieved_rate_hz, 1000.0);
  // period errors: 0, 10, 20, 10, 0, 0, ... -> max 20 us
  EXPECT_EQ(sum.period_error_max, microseconds(20));
  EXPECT_EQ(sum.period_max, microseconds(1010));
  EXPECT_EQ(sum.overruns, 1u);
  EXPECT_EQ(sum.compute_max, microseconds(1200));
  EXPECT_NE(sum.to_string().find("1000.0 Hz achieved"), std::string::npos);
}

}  // namespace
}  // namespace falconry::engine
