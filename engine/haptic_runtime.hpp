// The haptic thread: any HapticDevice, a task (a scene) that turns the
// device's pose into a wrench, the virtual fixtures and safety between them,
// at a fixed rate on its own thread. Each tick: take a new parameter set if
// one was published, read the device, run the task, add the fixtures, guard,
// write, publish a snapshot (lock-free), record it (lock-free). Starting and
// stopping leave every motor at zero: the device is stopped (zero output,
// deactivated) when the loop ends, however it ends.
#pragma once

#include <atomic>
#include <optional>
#include <thread>
#include <vector>

#include "core/exchange.hpp"
#include "devices/emulation/hand_probe.hpp"
#include "devices/haptic_device.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/haptic_task.hpp"
#include "engine/passivity_observer.hpp"
#include "engine/recorder.hpp"
#include "engine/safety.hpp"
#include "engine/snapshot.hpp"
#include "engine/virtual_fixture.hpp"

namespace falconry::engine {

// Called at the start and the end of every tick, on the haptic thread: for
// tests and profilers that watch what a tick does (no_allocation_test counts
// its heap allocations).
class TickProbe {
 public:
  virtual ~TickProbe() = default;
  virtual void begin() = 0;
  virtual void end() = 0;
};

struct RuntimeOptions {
  double rate_hz = kDefaultRateHz;
  ForceLimits limits{};
  bool request_realtime = false;  // SCHED_FIFO and mlockall for the haptic thread
  int cpu = -1;                   // >= 0: pin the haptic thread to this CPU
  Nanos duration = Nanos::max();  // the loop ends by itself after this much time
  // added to the task's wrench before the force guard (they outlive the runtime)
  std::vector<const VirtualFixture*> fixtures{};
  // an emulated operator's hand, for the record (it outlives the runtime)
  const devices::HandProbe* hand = nullptr;
  TickProbe* probe = nullptr;  // it outlives the runtime
  // On a simulated clock there is no deadline to keep: a full recorder's
  // ring makes the tick wait for its writer (back-pressure) instead of
  // losing the row. On the real clock a row that does not fit is lost,
  // counted, and reported when the recording stops.
  bool wait_for_recorder = false;
  // Hannaford and Ryu's passivity controller on the tool's port from the
  // first tick (the observer runs always; the panel can switch this live)
  bool passivity_controller = false;
};

class HapticRuntime {
 public:
  HapticRuntime(Clock& clock, devices::HapticDevice& device, HapticTask& task, RuntimeOptions options = {});
  ~HapticRuntime();  // stops
  HapticRuntime(const HapticRuntime&) = delete;
  HapticRuntime& operator=(const HapticRuntime&) = delete;

  // The device must have been started. The recorder, if any, must outlive the run.
  void start(Recorder* recorder = nullptr);
  // Ends the loop, joins the thread, stops the device (zero output).
  void stop();
  // Asks the loop to end after its current tick; safe from a signal handler.
  void request_stop() { loop_.stop(); }
  bool running() const { return running_.load(std::memory_order_acquire); }

  // UI side: the newest snapshot (single reader)
  const HapticSnapshot& latest() {
    snapshots_.update();
    return snapshots_.front();
  }
  // UI side: a new parameter set for the task, taken at the next tick boundary
  void publish_params(const ParamValues& values) { params_inbox_.publish(values); }
  // UI side: start or stop recording while running. The recorder must outlive
  // its attachment; detach returns once the haptic thread no longer uses it.
  void attach_recorder(Recorder* recorder) { recorder_.store(recorder); }
  void detach_recorder();

  // UI side: new limits, taken at the next tick boundary
  void set_limits(const ForceLimits& limits) { limits_inbox_.publish(limits); }
  // UI side: clears latched faults (the guard's, the device's) at the next
  // tick; the force ramps in again
  void clear_fault() { clear_requested_.store(true, std::memory_order_release); }
  // UI side: the passivity controller on or off, from the next tick
  void set_passivity_controller(bool on) { controller_on_.store(on, std::memory_order_release); }
  // UI side: the passivity observer counts from the next tick on (PassivityObserver::restart_count)
  void restart_energy_count() { restart_count_requested_.store(true, std::memory_order_release); }

  // UI side: the loop's figures so far, refreshed once a second by the haptic thread
  const LoopSummary& live_summary() {
    summaries_.update();
    return summaries_.front();
  }

  // after stop()
  LoopSummary summary() const { return loop_.statistics().summary(); }
  std::optional<RealtimeStatus> realtime() const { return realtime_; }
  const ForceGuard& guard() const { return guard_; }
  // the faults that came up over the run (how many times, and which), limits left out
  std::uint32_t fault_count() const { return fault_count_; }
  std::uint32_t faults_seen() const { return faults_seen_; }
  std::uint32_t device_fault_count() const { return device_fault_count_; }
  std::uint32_t device_faults_seen() const { return device_faults_seen_; }
  // the device's status of the last tick (after stop: how it ended)
  devices::DeviceStatus device_status() const { return device_status_.load(std::memory_order_acquire); }

 private:
  bool tick(const HapticLoop::TickInfo& t);
  bool run_tick(const HapticLoop::TickInfo& t);

  Clock& clock_;
  devices::HapticDevice& device_;
  HapticTask& task_;
  RuntimeOptions options_;
  HapticLoop loop_;
  ForceGuard guard_;
  TripleBuffer<HapticSnapshot> snapshots_;
  ParameterInbox<ForceLimits> limits_inbox_;
  ParameterInbox<ParamValues> params_inbox_{ParamValues{}};
  ParamValues params_{};
  std::uint64_t params_applied_ = 0;
  TripleBuffer<LoopSummary> summaries_{LoopSummary{}};
  std::atomic<bool> clear_requested_{false};
  std::atomic<bool> controller_on_{false};
  std::atomic<bool> restart_count_requested_{false};
  PassivityObserver observer_;
  std::atomic<Recorder*> recorder_{nullptr};
  std::atomic<std::uint64_t> ticks_done_{0};
  std::atomic<devices::DeviceStatus> device_status_{devices::DeviceStatus::ok};
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::optional<RealtimeStatus> realtime_;
  Nanos t0_{0};
  Nanos last_start_{0};
  std::uint32_t fault_count_ = 0;
  std::uint32_t last_faults_ = 0;
  std::uint32_t faults_seen_ = 0;
  std::uint32_t device_fault_count_ = 0;
  std::uint32_t last_device_faults_ = 0;
  std::uint32_t device_faults_seen_ = 0;
  devices::DeviceStatus last_status_ = devices::DeviceStatus::ok;
  bool seen_valid_ = false;
  static constexpr std::uint64_t kStartTicks = 5;
};

}  // namespace falconry::engine
