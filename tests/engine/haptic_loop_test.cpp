#include "engine/haptic_loop.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace falconry::engine {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

TEST(HapticLoop, TenSimulatedSecondsAtOneKilohertzAreTenThousandTicks) {
  SimulatedClock clock;
  HapticLoop loop(clock, LoopOptions{1000.0});
  std::uint64_t seen = 0;
  Nanos last{-1};
  const auto ticks = loop.run(seconds(10), [&](const HapticLoop::TickInfo& t) {
    EXPECT_EQ(t.index, seen);
    EXPECT_EQ(t.deadline, milliseconds(static_cast<long>(seen)));
    EXPECT_GT(t.now, last);
    last = t.now;
    ++seen;
    return true;
  });
  EXPECT_EQ(ticks, 10000u);
  EXPECT_EQ(seen, 10000u);
  const LoopSummary s = loop.statistics().summary();
  EXPECT_EQ(s.ticks, 10000u);
  EXPECT_DOUBLE_EQ(s.achieved_rate_hz, 1000.0);
  EXPECT_EQ(s.period_error_max, Nanos{0});
  EXPECT_EQ(s.overruns, 0u);
}

TEST(HapticLoop, RatesAreAbsoluteDeadlinesAtAnyAllowedRate) {
  for (double rate : {500.0, 2000.0, 4000.0}) {
    SimulatedClock clock;
    HapticLoop loop(clock, LoopOptions{rate});
    EXPECT_EQ(loop.run(seconds(1), [](const HapticLoop::TickInfo&) { return true; }),
              static_cast<std::uint64_t>(rate));
  }
  SimulatedClock clock;
  EXPECT_THROW(HapticLoop(clock, LoopOptions{100.0}), std::invalid_argument);
  EXPECT_THROW(HapticLoop(clock, LoopOptions{5000.0}), std::invalid_argument);
}

TEST(HapticLoop, StopsWhenTheTickSaysSoOrOnStop) {
  SimulatedClock clock;
  HapticLoop loop(clock, LoopOptions{1000.0});
  EXPECT_EQ(loop.run(seconds(10), [](const HapticLoop::TickInfo& t) { return t.index < 41; }), 42u);
  EXPECT_EQ(loop.run(seconds(10),
                     [&](const HapticLoop::TickInfo& t) {
                       if (t.index == 9) loop.stop();
                       return true;
                     }),
            10u);
}

TEST(HapticLoop, ALongTickSkipsMissedDeadlinesAndCountsAnOverrun) {
  SimulatedClock clock;
  HapticLoop loop(clock, LoopOptions{1000.0});
  const auto ticks = loop.run(milliseconds(20), [&](const HapticLoop::TickInfo& t) {
    if (t.index == 5) clock.advance(milliseconds(4) + std::chrono::microseconds(300));  // a 4.3 ms stall
    return true;
  });
  EXPECT_EQ(loop.statistics().summary().overruns, 1u);
  EXPECT_EQ(loop.missed_deadlines(), 4u);
  EXPECT_EQ(ticks, 16u);
}

}  // namespace
}  // namespace falconry::engine
