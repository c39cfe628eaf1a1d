#include "core/clock.hpp"

#include <cerrno>
#include <ctime>

namespace falconry {

namespace {
timespec to_timespec(Nanos t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.count() / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t.count() % 1'000'000'000);
  return ts;
}
}  // namespace

Nanos RealTimeClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Nanos{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec};
}

void RealTimeClock::sleep_until(Nanos t) {
  const timespec ts = to_timespec(t - spin_);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  if (spin_.count() > 0) {
    while (now() < t) {
    }
  }
}

void SimulatedClock::sleep_until(Nanos t) {
  std::int64_t current = now_.load(std::memory_order_acquire);
  // never goes backwards, even with several sleepers
  while (t.count() > current &&
         !now_.compare_exchange_weak(current, t.count(), std::memory_order_acq_rel)) {
  }
}

}  // namespace falconry
