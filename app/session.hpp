// One running scene on one device: what the desktop app shows and what a
// headless run renders. open() replaces whatever runs (the old device is
// stopped at zero force first), brings the new device up on a worker thread
// (firmware and homing take seconds), then starts the haptic loop. The UI
// thread reads snapshots and publishes gains and limits; it never touches the
// device or the scene's haptic state.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>

#include "app/config.hpp"
#include "app/device_rig.hpp"
#include "engine/haptic_runtime.hpp"
#include "engine/recorder.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_kind.hpp"

namespace falconry::app {

// SIGINT, SIGTERM and SIGHUP alike, for every command (main installs it
// first; SIGPIPE is ignored): the handler only sets a flag; a run ends at its next frame or poll
// with every device at zero force and every row written, and a device still
// homing stops homing.
void install_interrupt_handler();
bool interrupted();
// the first signal that came, by name ("SIGTERM"), or "" when none did
const char* interrupting_signal();

// what a runtime's run was, for its exit: the real-time grant, the loop's
// figures (untimed: a simulated clock's), the device's own report, the
// safety counts and every fault that came up
std::string runtime_report(const engine::HapticRuntime& runtime, bool untimed, const std::string& device_report = {});

enum class SessionPhase { kIdle, kStarting, kRunning, kStopped, kFailed };
const char* to_string(SessionPhase phase);

struct SessionOptions {
  Config config;
  std::string clock = "real";
  int spin_us = 0;
  bool request_realtime = true;  // SCHED_FIFO for the haptic thread (real clock)
  devices::PoseTrajectory script{};       // emulated operator: scripted (headless) or the mouse (empty)
  // or the scene's own scripted player (registered with it)
  bool scripted = false;
  devices::HandFeel hand = devices::soft_hand();  // the emulated operator's grip
  // or a script of the caller's that watches the scene (it runs on the haptic thread, as the scene does)
  std::function<devices::PoseTrajectory(scenes::Scene&)> script_for{};
  // changes to a scene's settings after its file and the configuration are read (an experiment's flags)
  std::function<void(scenes::SceneSettings&)> adjust_settings{};
  // a scene that is not in the registry (a demo's probe): opened whatever
  // scene name open() is given (it outlives the session)
  const scenes::SceneKind* kind = nullptr;
  Nanos duration = Nanos::max();
  // A recording from the first tick to the last, when either is set: every
  // row to `record_csv` (default <out>/session.csv), and every Nth kept in
  // memory (headless frames, the experiments' figures); the callers bound the run.
  std::filesystem::path record_csv;
  std::vector<std::string> record_fields;  // its columns (empty: every field)
  bool write_csv = true;                   // false: the rows are only kept in memory
  std::size_t keep_every = 0;
  // what the device's start is doing (firmware, homing), from the thread that starts it
  devices::StartProgress progress{};
  engine::TickProbe* probe = nullptr;  // watches every tick (tests); it outlives the session
};

class Session {
 public:
  explicit Session(SessionOptions options);
  ~Session();  // closes: every device at zero force, recordings on disk

  // starts `scene` on `device` (names as on the command line); false and
  // `error` when either name is wrong (what runs goes on) or the device
  // cannot be opened (what ran has stopped)
  bool open(const std::string& scene, const std::string& device, std::string& error);
  void close();
  // blocks until the device is up and running, or failed
  SessionPhase wait_started();
  // For runs with a set duration (run, headless, experiments): waits for the
  // device, runs the loop to its end or to Ctrl-C, then closes (zero force,
  // every row on disk). False and `error` when the device did not come up,
  // the recording lost rows, or nothing was recorded.
  bool run_to_end(std::string& error);
  // run_to_end: a signal ended the loop before its duration (one after the end cut nothing)
  bool cut_short() const { return cut_short_; }
  // run_to_end, then the report and where the device was left, for a
  // command's output: 0 when it ran (to its end or to a signal), 2 when it
  // failed (the reason on `err`), 130 when a signal came before it ran
  int run_and_report(std::ostream& out, std::ostream& err);
  // what run_and_report wrote on `err`, without its "falconry: " and its
  // newline, for a caller that says it in a message of its own
  static std::string reason(const std::string& err_text);
  // "device left at zero force ...", from the device's last output
  std::string exit_line();
  // after the loop: what happened, for the end of a run (real-time grant,
  // loop figures, each Falcon's counters, the guard's)
  std::string report() const;
  // the reports of the sessions a switch ended, in order (empty without one)
  const std::string& ended_reports() const { return ended_reports_; }
  // after the loop: the device stopped answering during the run
  bool ended_disconnected() const;

  SessionPhase phase() const { return phase_.load(std::memory_order_acquire); }
  std::string message() const;  // why it failed, or what it is doing
  const std::string& scene_name() const { return scene_name_; }
  const std::string& device_name() const { return device_name_; }

  // --- UI thread, valid after open() ---
  scenes::Scene* scene() { return scene_.get(); }
  DeviceRig* rig() { return rig_.get(); }
  // the newest snapshot, or nullptr before the loop runs
  const engine::HapticSnapshot* latest();
  void publish_params(const scenes::ParamValues& values);
  const scenes::ParamValues& published_params() const { return published_; }
  void set_limits(const engine::ForceLimits& limits);
  const engine::ForceLimits& limits() const { return limits_; }
  // what the scene and the limits started with (the panel's reset)
  const scenes::ParamValues& started_params() const { return started_; }
  const engine::ForceLimits& started_limits() const { return options_.config.limits; }
  void clear_fault();
  // the passivity controller on the tool's port (engine/passivity_observer.hpp), kept across switches
  void set_passivity_controller(bool on);
  bool passivity_controller() const { return controller_on_; }
  // the passivity observer counts from the next tick on (what was generated before is forgotten)
  void restart_energy_count() {
    if (runtime_) runtime_->restart_energy_count();
  }
  double rate_hz() const { return options_.config.rate_hz; }
  // b of Colgate and Schenkel's bound for what holds the tool: an emulated
  // hand's own damping (each grip's, the stylus held at both), or on a real
  // device the relaxed hand assumed (engine::kAssumedHandDamping_N_s_m); the
  // device's own friction, a few tenths, is left out, on the safe side
  struct HandDamping {
    double b_N_s_m = 0.0;
    const char* whose = "";
  };
  HandDamping hand_damping() const;
  bool simulated_clock() const { return options_.clock == "simulated"; }

  bool start_recording(const std::filesystem::path& csv, std::string& error);
  // the rows it wrote (all of them: the loop no longer adds any); `error`, when
  // given, says what failed (a full disk), else is left empty
  std::uint64_t stop_recording(std::string* error = nullptr);
  bool recording() const { return recorder_ != nullptr; }
  std::uint64_t recorded_rows() const { return recorder_ ? recorder_->written() : 0; }
  // rows of the whole run's recording (record_csv / keep_every) so far
  std::uint64_t run_rows() const { return keeper_ ? keeper_->written() : 0; }

  // while running: refreshed once a second
  engine::LoopSummary live_summary() { return runtime_ ? runtime_->live_summary() : engine::LoopSummary{}; }
  // after the loop ended
  engine::LoopSummary summary() const;
  const std::vector<engine::HapticSnapshot>& kept() const;
  bool running() const { return runtime_ && runtime_->running(); }

 private:
  void bring_up();

  SessionOptions options_;
  std::string scene_name_, device_name_;
  std::string ended_reports_;
  bool cut_short_ = false;  // run_to_end: a signal ended the loop before its duration
  // in this order, so they go in reverse: the loop, then the rig (whose hand
  // may call into the scene), then the scene
  const scenes::SceneKind* kind_ = nullptr;
  std::unique_ptr<scenes::Scene> scene_;
  std::unique_ptr<DeviceRig> rig_;
  std::unique_ptr<engine::HapticRuntime> runtime_;
  std::unique_ptr<engine::Recorder> recorder_;
  std::unique_ptr<engine::Recorder> keeper_;  // headless: keeps snapshots in memory
  std::thread starter_;
  std::atomic<SessionPhase> phase_{SessionPhase::kIdle};
  mutable std::mutex message_mutex_;  // UI and starter thread only, never the haptic thread
  std::string message_;
  scenes::ParamValues published_{};
  scenes::ParamValues started_{};
  Status recording_status_;  // how the run's recording ended
  engine::ForceLimits limits_{};
  bool controller_on_ = false;
};

}  // namespace falconry::app
