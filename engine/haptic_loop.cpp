#include "engine/haptic_loop.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace falconry::engine {

std::string RealtimeStatus::to_string() const {
  std::string s = fifo ? "SCHED_FIFO granted" : "SCHED_FIFO refused (" + fifo_error + ")";
  s += locked ? ", memory locked" : ", mlockall refused (" + lock_error + ")";
  if (cpu >= 0) s += ", pinned to CPU " + std::to_string(cpu);
  if (!cpu_error.empty()) s += ", not pinned (" + cpu_error + ")";
  if (!fifo || !locked) {
    s += "; timing may suffer. Run as root, or give your user an rtprio and memlock limit "
         "(see docs/hardware.md)";
  }
  return s;
}

RealtimeStatus request_realtime(int priority) {
  RealtimeStatus status;
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    status.fifo = true;
  } else {
    status.fifo_error = std::strerror(errno);
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    status.locked = true;
  } else {
    status.lock_error = std::strerror(errno);
  }
  return status;
}

bool pin_to_cpu(int cpu, std::string& error) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) {
    error = "no CPU " + std::to_string(cpu);
    return false;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0) {
    error = "CPU " + std::to_string(cpu) + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

bool cpu_available(int cpu, std::string& error) {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) != 0) {
    error = std::strerror(errno);
    return false;
  }
  if (cpu >= 0 && cpu < CPU_SETSIZE && CPU_ISSET(cpu, &set)) return true;
  std::string cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    if (!cpus.empty()) cpus += ' ';
    cpus += std::to_string(c);
  }
  error = "there is no CPU " + std::to_string(cpu) + " to pin the haptic thread to; this process may run on CPU " + cpus;
  return false;
}

bool avoid_cpu(int cpu, std::string& error) {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) != 0) {
    error = std::strerror(errno);
    return false;
  }
  if (cpu < 0 || cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &set) || CPU_COUNT(&set) < 2) {
    error = "cannot keep off CPU " + std::to_string(cpu) + " with " + std::to_string(CPU_COUNT(&set)) + " CPUs";
    return false;
  }
  CPU_CLR(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0) {
    error = std::strerror(errno);
    return false;
  }
  return true;
}

HapticLoop::HapticLoop(Clock& clock, LoopOptions options)
    : clock_(clock),
      period_(tick_period(options.rate_hz)),
      stats_(period_) {
  if (!(options.rate_hz >= kMinRateHz && options.rate_hz <= kMaxRateHz)) {
    char range[64];
    std::snprintf(range, sizeof range, "%g-%g Hz", kMinRateHz, kMaxRateHz);
    throw std::invalid_argument(std::string("haptic rate must be within ") + range);
  }
}

std::uint64_t HapticLoop::run(Nanos duration, const Tick& tick) {
  const Nanos t0 = clock_.now();
  const Nanos end = t0 + duration;
  TickInfo info;
  info.dt_s = to_seconds(period_);
  Nanos deadline = t0;
  std::uint64_t ticks = 0;
  while (deadline < end && !stop_.load(std::memory_order_acquire)) {
    clock_.sleep_until(deadline);
    info.now = clock_.now();
    info.deadline = deadline;
    info.index = ticks;
    const bool go_on = tick(info);
    const Nanos done = clock_.now();
    stats_.record(deadline, info.now, done - info.now);
    ++ticks;
    if (!go_on) break;
    deadline += period_;
    // more than a period late: skip to the next deadline still ahead
    if (done > deadline + period_) {
      const std::int64_t behind = ((done - deadline).count() + period_.count() - 1) / period_.count();
      deadline += behind * period_;
      missed_ += static_cast<std::uint64_t>(behind);
    }
  }
  return ticks;
}

}  // namespace falconry::engine
