#include "app/session.hpp"

#include "app/device_config.hpp"
#include "scenes/registry.hpp"

#include <csignal>
#include <cstdio>

namespace falconry::app {

namespace {
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void on_session_interrupt(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);
  g_interrupted.store(true);
}
}  // namespace

void install_interrupt_handler() {
  struct sigaction a {};
  a.sa_handler = on_session_interrupt;
  sigemptyset(&a.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &a, nullptr);
  // a closed stdout (a pipe to `head`) fails the writes, which are checked;
  // it must not end the process with a device running
  std::signal(SIGPIPE, SIG_IGN);
  // a file size limit (ulimit -f) fails the write with EFBIG, which is
  // checked and said; SIGXFSZ's default would end the process mid-row
  std::signal(SIGXFSZ, SIG_IGN);
}
bool interrupted() { return g_interrupted.load(); }
const char* interrupting_signal() {
  switch (g_signal.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "";
  }
}

const char* to_string(SessionPhase p) {
  switch (p) {
    case SessionPhase::kIdle: return "idle";
    case SessionPhase::kStarting: return "starting";
    case SessionPhase::kRunning: return "running";
    case SessionPhase::kStopped: return "stopped";
    case SessionPhase::kFailed: return "failed";
  }
  return "?";
}

Session::Session(SessionOptions options) : options_(std::move(options)), limits_(options_.config.limits) {}

Session::~Session() { close(); }

std::string Session::message() const {
  std::lock_guard lock(message_mutex_);
  return message_;
}

bool Session::open(const std::string& scene, const std::string& device, std::string& error) {
  // everything that can be checked without the hardware first: a bad name
  // leaves what runs alone
  const scenes::SceneKind* kind = options_.kind ? options_.kind : scenes::find_scene(scene);
  if (!kind) {
    error = "unknown scene '" + scene + "'; the scenes are:";
    for (const std::string& n : scenes::scene_names()) error += " " + n;
    return false;
  }
  const std::unique_ptr<scenes::SceneSettings> settings = kind->defaults();
  if (Status s = load_scene_settings(*kind, options_.config, *settings); !s) {
    error = s.message();
    return false;
  }
  if (options_.adjust_settings) {
    options_.adjust_settings(*settings);
    if (const std::string why = settings->check(); !why.empty()) {
      error = why;
      return false;
    }
  }
  auto new_scene = settings->make();
  DeviceChoice choice;
  if (Status s = parse_device(device, choice); !s) {
    error = s.message();
    return false;
  }
  // then the old session goes, wholly, before the new device is opened (it
  // may be the same USB device): the loop first, then the rig (its hand may
  // call into the old scene), then the scene
  close();
  // what the old one did is said before it goes (the window's exit report is the last one's)
  if (runtime_) ended_reports_ += "the " + scene_name_ + " on " + device_name_ + ", before the switch:\n" + report();
  runtime_.reset();
  keeper_.reset();
  recording_status_ = Status::ok();
  rig_.reset();
  scene_.reset();

  RigOptions ro;
  ro.choice = choice;
  ro.clock = options_.clock;
  ro.spin_us = options_.spin_us;
  ro.firmware = options_.config.firmware;
  ro.serial = options_.config.serial;
  ro.serial_2 = options_.config.serial_2;
  ro.wrist_serial = options_.config.wrist_serial;
  ro.silence.timeout = options_.config.device_timeout;
  ro.hand = options_.hand;
  ro.script = options_.script_for  ? options_.script_for(*new_scene)
              : options_.scripted ? kind->player(*new_scene)
                                  : options_.script;
  Status built;
  auto rig = DeviceRig::create(ro, built);
  if (!rig) {
    error = built.message() + " (nothing is running now)";
    {
      std::lock_guard lock(message_mutex_);
      message_ = error;
    }
    phase_.store(SessionPhase::kFailed, std::memory_order_release);
    return false;
  }
  scene_ = std::move(new_scene);
  rig_ = std::move(rig);
  scene_name_ = scene;
  device_name_ = app::device_name(choice);
  kind_ = kind;
  published_ = scene_->values();
  started_ = published_;
  scene_->apply(published_);
  scene_->attach(rig_->device().degrees_of_freedom());

  engine::RuntimeOptions opts;
  opts.rate_hz = options_.config.rate_hz;
  opts.limits = limits_;
  opts.request_realtime = options_.request_realtime && options_.clock == "real";
  opts.cpu = options_.clock == "real" ? options_.config.haptic_cpu : -1;
  opts.duration = options_.duration;
  opts.fixtures = rig_->fixtures();
  opts.hand = rig_->hand_probe();
  opts.probe = options_.probe;
  opts.wait_for_recorder = options_.clock == "simulated";
  opts.passivity_controller = controller_on_;
  runtime_ = std::make_unique<engine::HapticRuntime>(rig_->clock(), rig_->device(), *scene_, opts);
  if (options_.keep_every || !options_.record_csv.empty()) {
    const std::filesystem::path csv = !options_.write_csv           ? std::filesystem::path()
                                      : options_.record_csv.empty() ? options_.config.out / "session.csv"
                                                                    : options_.record_csv;
    Status s;
    if (!csv.empty()) s = make_output_folder(csv.parent_path().empty() ? std::filesystem::path(".") : csv.parent_path());
    if (!s) {
      error = s.message();
      return false;
    }
    // every kept row, for the whole run (the callers bound its length)
    const double ticks = options_.duration == Nanos::max() || !options_.keep_every
                             ? 200000.0
                             : to_seconds(options_.duration) * options_.config.rate_hz / double(options_.keep_every);
    const std::vector<engine::SnapshotField> all = scenes::session_fields(*kind_, *scene_);
    std::vector<engine::SnapshotField> columns = all;
    std::string missing;
    if (!options_.record_fields.empty() && !engine::select_fields(all, options_.record_fields, columns, missing)) {
      error = "cannot record '" + missing + "': no such column";
      return false;
    }
    keeper_ = std::make_unique<engine::Recorder>(csv, std::move(columns), s, options_.keep_every,
                                                 static_cast<std::size_t>(ticks) + 16);
    if (!s) {
      error = s.message();
      keeper_.reset();
      return false;
    }
  }
  {
    std::lock_guard lock(message_mutex_);
    message_ = "bringing up " + rig_->describe() + " (firmware, homing)";
  }
  phase_.store(SessionPhase::kStarting, std::memory_order_release);
  starter_ = std::thread([this] { bring_up(); });
  return true;
}

void Session::bring_up() {
  const Status s = rig_->start([this](const std::string& line) {
    {
      std::lock_guard lock(message_mutex_);
      message_ = line;
    }
    if (options_.progress) options_.progress(line);
  });
  if (!s) {
    {
      std::lock_guard lock(message_mutex_);
      message_ = s.message();
    }
    rig_->device().stop();
    phase_.store(SessionPhase::kFailed, std::memory_order_release);
    return;
  }
  runtime_->start(keeper_.get());
  {
    std::lock_guard lock(message_mutex_);
    message_ = rig_->describe() + ": running " + scene_->title();
  }
  phase_.store(SessionPhase::kRunning, std::memory_order_release);
}

SessionPhase Session::wait_started() {
  // a signal while the device homes stops the homing
  while (phase() == SessionPhase::kStarting && !interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (phase() == SessionPhase::kStarting && rig_) rig_->device().cancel_start();
  if (starter_.joinable()) starter_.join();
  return phase();
}

bool Session::run_to_end(std::string& error) {
  if (wait_started() != SessionPhase::kRunning) {
    error = message();
    return false;
  }
  while (running() && !interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // a signal that comes once the loop has ended by itself stopped nothing
  cut_short_ = running();
  close();
  if (!recording_status_) {
    error = recording_status_.message();
    return false;
  }
  if (keeper_ && keeper_->written() == 0) {
    error = "the run recorded nothing";
    return false;
  }
  return true;
}

std::string Session::report() const {
  if (!runtime_) return {};
  return runtime_report(*runtime_, simulated_clock(), rig_ ? rig_->report() : std::string());
}

std::string runtime_report(const engine::HapticRuntime& runtime, bool untimed, const std::string& device_report) {
  std::string r;
  if (const auto rt = runtime.realtime()) r += "real-time: " + rt->to_string() + '\n';
  const engine::LoopSummary loop = runtime.summary();
  r += "loop: " + (untimed ? loop.to_string_untimed() : loop.to_string()) + '\n';
  r += device_report;
  const engine::ForceGuard& g = runtime.guard();
  r += "safety: " + std::to_string(g.non_finite_count()) + " non-finite wrenches, " +
       std::to_string(g.limited_count()) + " ticks at a force or torque limit, " + std::to_string(g.stall_count()) +
       " loop stalls\n";
  // every fault that came up, named, though it has passed
  r += "faults: " + std::to_string(runtime.fault_count()) + " came up" +
       (runtime.fault_count() ? " (" + engine::fault_text(runtime.faults_seen()).substr(1) + ")" : std::string()) +
       "; device faults: " + std::to_string(runtime.device_fault_count()) + " came up" +
       (runtime.device_fault_count()
            ? " (" + devices::device_fault_text(runtime.device_faults_seen()).substr(1) + ")"
            : std::string()) +
       '\n';
  return r;
}

bool Session::ended_disconnected() const {
  return runtime_ && runtime_->device_status() == devices::DeviceStatus::disconnected;
}

int Session::run_and_report(std::ostream& out, std::ostream& err) {
  std::string error;
  const bool ran = run_to_end(error);
  // a signal between homing and the first row stopped it before it began too
  const bool began = phase() == SessionPhase::kStopped && (!keeper_ || keeper_->written() > 0);
  out << report() << exit_line() << '\n';
  if (interrupted() && (cut_short_ || !began)) {
    out << (began ? "stopped early by a signal: every row up to then is kept\n"
                  : "stopped by a signal before the run began\n");
  }
  if (ran) return 0;
  err << "falconry: " << error << '\n';
  return interrupted() && !began ? 130 : 2;
}

std::string Session::reason(const std::string& e) {
  std::string r = e;
  for (std::size_t at; (at = r.find("falconry: ")) != std::string::npos;) r.erase(at, 10);
  while (!r.empty() && r.back() == '\n') r.pop_back();
  return r;
}

std::string Session::exit_line() {
  if (!rig_) return "no device was opened";
  const devices::DeviceOutput& d = rig_->device().output();
  char line[160];
  std::snprintf(line, sizeof line, "device left at %s force: |F| = %.3g N, |tau| = %.3g N m",
                d.force_N == Vec3::Zero() && d.torque_Nm == Vec3::Zero() ? "zero" : "NON-ZERO", d.force_N.norm(),
                d.torque_Nm.norm());
  return line;
}

void Session::close() {
  // a device still homing stops homing
  if (phase() == SessionPhase::kStarting && rig_) rig_->device().cancel_start();
  if (starter_.joinable()) starter_.join();
  // a panel recording still open is closed here; what failed is the exit's to say
  if (std::string error; stop_recording(&error), !error.empty() && recording_status_)
    recording_status_ = Status::error(error);
  if (runtime_) runtime_->stop();  // the device ends at zero force
  if (keeper_) {
    const Status s = keeper_->stop();
    if (!s && recording_status_) recording_status_ = s;
  }
  if (phase() == SessionPhase::kRunning) phase_.store(SessionPhase::kStopped, std::memory_order_release);
}

const engine::HapticSnapshot* Session::latest() {
  if (!runtime_ || phase() == SessionPhase::kStarting || phase() == SessionPhase::kFailed ||
      phase() == SessionPhase::kIdle)
    return nullptr;
  return &runtime_->latest();
}

void Session::publish_params(const scenes::ParamValues& values) {
  published_ = values;
  if (runtime_) runtime_->publish_params(values);
}

void Session::set_limits(const engine::ForceLimits& limits) {
  limits_ = limits;
  if (runtime_) runtime_->set_limits(limits);
}

Session::HandDamping Session::hand_damping() const {
  if (rig_ && rig_->hand() && options_.hand.holds) {
    return {options_.hand.grip.damping_N_s_m * rig_->grips(), "the emulated hand's"};
  }
  return {engine::kAssumedHandDamping_N_s_m, "a relaxed hand's, assumed"};
}

void Session::clear_fault() {
  if (runtime_) runtime_->clear_fault();
}

void Session::set_passivity_controller(bool on) {
  controller_on_ = on;
  if (runtime_) runtime_->set_passivity_controller(on);
}

bool Session::start_recording(const std::filesystem::path& csv, std::string& error) {
  if (!runtime_ || phase() != SessionPhase::kRunning) {
    error = "nothing is running to record yet";
    return false;
  }
  if (recorder_ || keeper_) {
    error = "already recording";
    return false;
  }
  if (csv.has_parent_path()) {
    if (Status folder = make_output_folder(csv.parent_path()); !folder) {
      error = folder.message();
      return false;
    }
  }
  Status s;
  auto r = std::make_unique<engine::Recorder>(csv, scenes::session_fields(*kind_, *scene_), s);
  if (!s) {
    error = s.message();
    return false;
  }
  recorder_ = std::move(r);
  runtime_->attach_recorder(recorder_.get());
  return true;
}

std::uint64_t Session::stop_recording(std::string* error) {
  if (!recorder_) return 0;
  runtime_->detach_recorder();
  const Status s = recorder_->stop();
  const std::uint64_t rows = recorder_->written();
  if (!s && error) *error = s.message();
  recorder_.reset();
  return rows;
}

engine::LoopSummary Session::summary() const { return runtime_ ? runtime_->summary() : engine::LoopSummary{}; }

const std::vector<engine::HapticSnapshot>& Session::kept() const {
  static const std::vector<engine::HapticSnapshot> none;
  return keeper_ ? keeper_->kept() : none;
}

}  // namespace falconry::app
