#include "core/clock.hpp"

#include <gtest/gtest.h>

namespace falconry {
namespace {

using std::chrono::milliseconds;

TEST(SimulatedClock, MovesOnlyWhenSleptAndNeverBackwards) {
  SimulatedClock clock(milliseconds(5));
  EXPECT_EQ(clock.now(), milliseconds(5));
  clock.sleep_until(milliseconds(12));
  EXPECT_EQ(clock.now(), milliseconds(12));
  clock.sleep_until(milliseconds(3));
  EXPECT_EQ(clock.now(), milliseconds(12));
  clock.sleep_for(milliseconds(1));
  EXPECT_EQ(clock.now(), milliseconds(13));
}

TEST(RealTimeClock, SleepsUntilTheDeadline) {
  RealTimeClock clock;
  const Nanos deadline = clock.now() + milliseconds(2);
  clock.sleep_until(deadline);
  EXPECT_GE(clock.now(), deadline);
}

}  // namespace
}  // namespace falconry
