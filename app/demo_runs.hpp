// The demos' sweeps: each point its own session on its own simulated clock,
// two at a time (a session's thread waits on its haptic thread about as much
// as it works, and the machine has two cores); a signal leaves out the points
// it cut short or kept from starting.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <string>
#include <thread>
#include <vector>

#include "app/session.hpp"

namespace falconry::app {

// job(i) for every i < n, on this thread and one more; job must be safe to
// run twice at once (each with its own i)
template <class Job>
void run_two_at_a_time(std::size_t n, Job&& job) {
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) job(i);
  };
  std::thread second(work);
  work();
  second.join();
}

// a point's session: simulated time for `seconds`, every row kept in memory, no CSV
SessionOptions sweep_session(const Config& config, double seconds);

// How the sweep's sessions left their devices, each checked at its end
// (one cut short by a signal too)
struct SweepTally {
  std::atomic<std::size_t> sessions{0}, at_zero{0};
  // "each of the 36 sessions left its device at zero force", or how many did not
  std::string said() const;
};

// One point: `session` runs `scene` on `device` to its end. Its rows, or
// nullptr: when a signal cut it short (the point is left out) or when it
// failed (then `error` says why, after `what`). `tally` counts how it left its device.
const std::vector<engine::HapticSnapshot>* run_sweep_point(Session& session, const std::string& scene,
                                                            const std::string& device, const std::string& what,
                                                            SweepTally& tally, std::string& error);

// After the sweep: the first point's error, if any; else the points not done
// (a signal) are dropped, and a sweep with none done is an error.
template <class Point>
bool finish_sweep(std::vector<Point>& points, const std::vector<std::string>& errors, std::size_t& planned,
                  bool& stopped_early, const char* each, const SweepTally& tally, std::string& error) {
  for (const std::string& e : errors) {
    if (e.empty()) continue;
    error = e;
    return false;
  }
  planned = points.size();
  points.erase(std::remove_if(points.begin(), points.end(), [](const Point& p) { return !p.done; }), points.end());
  stopped_early = points.size() < planned;
  if (points.empty()) {
    error = std::string("stopped by a signal before the first ") + each + " finished; nothing written; " + tally.said();
    return false;
  }
  return true;
}

}  // namespace falconry::app
