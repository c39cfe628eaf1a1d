#include "engine/haptic_runtime.hpp"

#include <algorithm>
#include <limits>

namespace falconry::engine {

HapticRuntime::HapticRuntime(Clock& clock, devices::HapticDevice& device, HapticTask& task, RuntimeOptions options)
    : clock_(clock),
      device_(device),
      task_(task),
      options_(std::move(options)),
      loop_(clock, LoopOptions{options_.rate_hz}),
      guard_(options_.limits),
      limits_inbox_(options_.limits) {
  controller_on_.store(options_.passivity_controller, std::memory_order_release);
}

HapticRuntime::~HapticRuntime() { stop(); }

void HapticRuntime::start(Recorder* recorder) {
  if (running()) return;
  if (thread_.joinable()) thread_.join();  // a run that ended by itself
  recorder_.store(recorder);
  loop_.rearm();
  seen_valid_ = false;
  observer_.reset();
  device_status_.store(devices::DeviceStatus::ok, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] {
    if (options_.request_realtime) realtime_ = request_realtime();
    if (options_.cpu >= 0) {
      RealtimeStatus& rt = realtime_ ? *realtime_ : realtime_.emplace();
      if (pin_to_cpu(options_.cpu, rt.cpu_error)) rt.cpu = options_.cpu;
    }
    t0_ = clock_.now();
    last_start_ = t0_;
    guard_.start(t0_);
    // until stop(), or the set duration
    const Nanos forever{std::numeric_limits<std::int64_t>::max() / 4};
    loop_.run(std::min(options_.duration, forever), [this](const HapticLoop::TickInfo& t) { return tick(t); });
    // however the loop ended, the motors end at zero
    device_.write(Vec3::Zero(), Vec3::Zero());
    device_.stop();
    running_.store(false, std::memory_order_release);
  });
}

void HapticRuntime::detach_recorder() {
  recorder_.store(nullptr);
  // a tick that loaded the old pointer finishes with it before it counts itself
  const std::uint64_t seen = ticks_done_.load();
  while (running() && ticks_done_.load() <= seen) std::this_thread::sleep_for(std::chrono::microseconds(200));
}

void HapticRuntime::stop() {
  loop_.stop();
  if (thread_.joinable()) thread_.join();
}

bool HapticRuntime::tick(const HapticLoop::TickInfo& t) {
  if (options_.probe) options_.probe->begin();
  const bool go_on = run_tick(t);
  if (options_.probe) options_.probe->end();
  return go_on;
}

bool HapticRuntime::run_tick(const HapticLoop::TickInfo& t) {
  using devices::DeviceStatus;
  ForceLimits limits;
  if (limits_inbox_.take(limits)) guard_.set_limits(limits, t.now);
  if (clear_requested_.exchange(false, std::memory_order_acq_rel)) {
    guard_.clear_fault(t.now);
    device_.clear_faults();
  }
  if (params_inbox_.take(params_)) {
    task_.apply(params_);
    ++params_applied_;
  }
  if (restart_count_requested_.exchange(false, std::memory_order_acq_rel)) observer_.restart_count(task_.stored_energy_J());
  const DeviceStatus read = device_.read(t.now);
  const devices::DeviceSample& sample = device_.sample();
  const double t_s = to_seconds(t.now - t0_);
  Wrench wanted;
  PassivityControl control;
  if (sample.valid) {
    observer_.observe(sample.position_m, sample.orientation);
    wanted = task_.tick(sample, t_s, t.dt_s);
    // the fixtures join before the guard: limited and ramped like the rest
    for (const VirtualFixture* f : options_.fixtures) {
      const Wrench w = f->wrench(sample);
      wanted.force_N += w.force_N;
      wanted.torque_Nm += w.torque_Nm;
    }
    // the passivity controller sees the whole port (task and fixtures), and
    // is limited and ramped like them
    if (controller_on_.load(std::memory_order_acquire)) {
      control = passivity_control(observer_, t.dt_s, task_.stored_energy_J());
      wanted.force_N += control.wrench.force_N;
      wanted.torque_Nm += control.wrench.torque_Nm;
    }
  } else {
    observer_.lose_pose();
  }
  const Nanos period = t.index ? t.now - last_start_ : loop_.period();
  last_start_ = t.now;
  // after a stall the devices' own watchdogs have cut their motors; their
  // drivers clear a watchdog's latch when replies resume (a user's clear is
  // for the faults that need one), and the guard ramps the force in again
  const std::uint64_t stalls = guard_.stall_count(), limited = guard_.limited_count();
  Wrench out = guard_.filter(wanted, t.now, period, loop_.period());
  const std::uint32_t guard_faults = (guard_.stall_count() != stalls ? kFaultLoopStall : 0u) |
                                     (guard_.limited_count() != limited ? kFaultLimited : 0u);
  // zero force on a device fault; when the device is well again (it answers
  // after a silence, a transfer goes through) the force ramps in from zero
  if (read != DeviceStatus::ok) {
    out = Wrench{};
  } else if (last_status_ != DeviceStatus::ok) {
    guard_.start(t.now);
    out = Wrench{};
  }
  const DeviceStatus status = worst(read, device_.write(out.force_N, out.torque_Nm));
  last_status_ = status;
  device_status_.store(status, std::memory_order_release);
  const devices::DeviceOutput& o = device_.output();
  observer_.sent(o.force_N, o.torque_Nm);
  if (sample.valid) task_.rendered(Wrench{o.force_N, o.torque_Nm});

  HapticSnapshot& s = snapshots_.back();
  s.t_s = t_s;
  s.tick = t.index;
  s.falcon_position_m = sample.falcon_position_m;
  s.tool_position_m = sample.position_m;
  s.tool_velocity_m_s = sample.velocity_m_s;
  s.orientation_wxyz = {sample.orientation.w(), sample.orientation.x(), sample.orientation.y(), sample.orientation.z()};
  s.buttons = sample.buttons;
  s.force_N = o.force_N;
  s.torque_Nm = o.torque_Nm;
  s.joint_torque_Nm = o.joint_torque_Nm;
  s.motor_commands = o.motor_commands;
  s.energy_J = observer_.energy().translation_J;
  s.energy_rotation_J = observer_.energy().rotation_J;
  s.stored_energy_J = task_.stored_energy_J();
  s.controller_damping_N_s_m = control.damping_N_s_m;
  s.controller_damping_Nm_s_rad = control.damping_Nm_s_rad;
  s.controller_on = controller_on_.load(std::memory_order_relaxed);
  s.period_error_us = 1e-3 * double((period - loop_.period()).count());
  s.compute_us = 1e-3 * double((clock_.now() - t.now).count());
  // a device that has not yet reported a position in its first few ticks is
  // starting, not faulty (its output is zero all the same)
  seen_valid_ = seen_valid_ || sample.valid;
  const bool kinematics_fault = !sample.valid && (seen_valid_ || t.index >= kStartTicks);
  const std::uint32_t faults = (kinematics_fault ? kFaultKinematics : 0u) |
                               (status == DeviceStatus::disconnected ? kFaultDisconnected : 0u) |
                               (status == DeviceStatus::error ? kFaultDevice : 0u) |
                               (guard_.fault_latched() ? kFaultNonFiniteWrench : 0u) |
                               (o.saturated ? kFaultSaturated : 0u) | guard_faults | task_.faults();
  // a fault that was not there the tick before is a new one (a limit reached
  // is not a fault: it is counted on its own)
  if (faults & ~last_faults_ & ~(kFaultSaturated | kFaultLimited)) ++fault_count_;
  last_faults_ = faults;
  faults_seen_ |= faults & ~(kFaultSaturated | kFaultLimited);
  s.faults = faults;
  s.fault_count = fault_count_;
  s.faults_seen = faults_seen_;
  const std::uint32_t device_faults = sample.faults;
  if (device_faults & ~last_device_faults_) ++device_fault_count_;
  last_device_faults_ = device_faults;
  device_faults_seen_ |= device_faults;
  s.device_faults = device_faults;
  s.device_fault_count = device_fault_count_;
  s.device_faults_seen = device_faults_seen_;
  s.overruns = loop_.statistics().overruns();
  s.ramp = guard_.ramp_factor(t.now);
  s.params_applied = params_applied_;
  task_.annotate(s);
  if (options_.hand) {
    const devices::HandReading h = options_.hand->reading(sample);
    s.operator_force_N = h.force_N;
    s.operator_torque_Nm = h.torque_Nm;
    s.operator_joint_torque_Nm = h.joint_torque_Nm;
  }
  if (Recorder* r = recorder_.load()) {
    if (options_.wait_for_recorder) {
      while (!r->try_record(s)) std::this_thread::yield();
    } else {
      r->record(s);
    }
  }
  snapshots_.publish();
  // once a second: 0.05 us, 6 us with a 15 ms tail to walk (engine_bench BM_LoopSummaryOnceASecond)
  if (t.index % static_cast<std::uint64_t>(std::max(1.0, options_.rate_hz)) == 0) {
    summaries_.back() = loop_.statistics().summary();
    summaries_.publish();
  }
  ticks_done_.fetch_add(1);
  return status != DeviceStatus::disconnected;
}

}  // namespace falconry::engine
