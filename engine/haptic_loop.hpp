// A loop that calls a tick at a fixed rate on absolute deadlines
// (t0 + k * period), never drifting, and keeps statistics of how well it did.
// Late ticks are not made up in a burst: missed deadlines are skipped and counted.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "core/clock.hpp"
#include "engine/loop_statistics.hpp"

namespace falconry::engine {

// the haptic rate: its default and the range a loop accepts
inline constexpr double kDefaultRateHz = 1000.0;
inline constexpr double kMinRateHz = 500.0;
inline constexpr double kMaxRateHz = 4000.0;

// a haptic rate's tick, to the nanosecond
inline Nanos tick_period(double rate_hz) { return Nanos{static_cast<std::int64_t>(std::llround(1e9 / rate_hz))}; }

struct LoopOptions {
  double rate_hz = kDefaultRateHz;
};

// What the OS granted when the loop asked for real-time treatment.
struct RealtimeStatus {
  bool fifo = false;    // SCHED_FIFO granted
  bool locked = false;  // mlockall granted
  std::string fifo_error;
  std::string lock_error;
  int cpu = -1;  // the CPU the thread was pinned to, or -1
  std::string cpu_error;
  std::string to_string() const;
};

// Pins the calling thread to one CPU (a haptic thread away from the renderer's).
// False and `error` when the CPU does not exist or pinning is refused.
bool pin_to_cpu(int cpu, std::string& error);
// whether this process may run on `cpu`; when not, `error` lists those it may run on
bool cpu_available(int cpu, std::string& error);
// Keeps the calling thread, and the threads it starts from now on (Mesa's
// llvmpipe workers among them), off one CPU: the renderer's side of the above.
bool avoid_cpu(int cpu, std::string& error);

// Asks for SCHED_FIFO at `priority` for the calling thread and for locked
// memory; reports what was refused instead of hiding it.
RealtimeStatus request_realtime(int priority = 80);

class HapticLoop {
 public:
  struct TickInfo {
    Nanos now{0};       // when the tick started
    Nanos deadline{0};  // when it was due
    std::uint64_t index = 0;
    double dt_s = 0.0;  // nominal period
  };
  // return false to stop the loop after this tick
  using Tick = std::function<bool(const TickInfo&)>;

  HapticLoop(Clock& clock, LoopOptions options);

  // Runs ticks until `duration` of deadlines has passed, the tick returns
  // false, or stop() is called. Returns the number of ticks run.
  std::uint64_t run(Nanos duration, const Tick& tick);
  // safe from any thread and from a signal handler
  // Ends run() after its current tick, or, called before run() starts, makes
  // it return at once: a stop is never lost to a thread that starts late.
  void stop() { stop_.store(true, std::memory_order_release); }
  // clears a stop, for the next run(); call before the thread that runs starts
  void rearm() { stop_.store(false, std::memory_order_release); }

  Nanos period() const { return period_; }
  const LoopStatistics& statistics() const { return stats_; }
  std::uint64_t missed_deadlines() const { return missed_; }

 private:
  Clock& clock_;
  Nanos period_;
  LoopStatistics stats_;
  std::atomic<bool> stop_{false};
  std::uint64_t missed_ = 0;
};

}  // namespace falconry::engine
