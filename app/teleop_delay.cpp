#include "app/teleop_delay.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <thread>

#include "app/needle_experiment.hpp"
#include "app/session.hpp"
#include "app/teleop_command.hpp"
#include "core/low_pass.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/plot.hpp"
#include "engine/recorder.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/registry.hpp"
#include "scenes/teleop/remote_scenes.hpp"
#include "scenes/teleop/teleop_scene.hpp"

extern char** environ;

namespace falconry::app {

namespace {

// the ripple's band: above what a hand moves at (chosen: 20 Hz)
constexpr double kRippleCutoffHz = 20.0;
// --remote: a slave silent this long mid-run has stopped (chosen: 1 s, twenty deadlines)
constexpr double kSlaveSilence_s = 1.0;

}  // namespace

TeleopRun judge_teleop_run(const std::vector<engine::HapticSnapshot>& rows, double rate_hz, bool remote) {
  TeleopRun r;
  r.remote = remote;
  if (rows.empty()) return r;
  const double dt = 1.0 / rate_hz;
  double best = -INFINITY, pos2 = 0.0, force2 = 0.0, ripple2 = 0.0;
  std::size_t limited = 0, judged = 0;
  Vec3 slow = rows.front().force_N;
  const double a = low_pass_factor(dt, kRippleCutoffHz);
  bool was_faulted = false;
  for (const engine::HapticSnapshot& s : rows) {
    const double count = engine::dissipated_energy_J(s);
    best = std::max(best, count);
    r.max_energy_generated_J = std::max(r.max_energy_generated_J, best - count);
    const scenes::NeedleView v = engine::read_view<scenes::NeedleView>(s);
    pos2 += (scenes::body_position(v.master_target) - scenes::body_position(v.tip)).squaredNorm();
    const auto& slave_force = remote ? s.link.remote_force_N : s.link.slave_force_now_N;
    force2 += (s.force_N - Eigen::Map<const Vec3>(slave_force.data())).squaredNorm();
    slow += a * (s.force_N - slow);
    if (s.t_s >= kStartTransient_s) {
      ripple2 += (s.force_N - slow).squaredNorm();
      ++judged;
    }
    limited += (s.faults & (engine::kFaultLimited | engine::kFaultSaturated)) != 0;
    r.peak_force_N = std::max(r.peak_force_N, s.force_N.norm());
    r.deepest_m = std::max(r.deepest_m, v.depth_m);
    const bool faulted = (s.faults & engine::kFaultSlave) != 0;
    r.slave_faults += faulted && !was_faulted;
    was_faulted = faulted;
  }
  const double n = static_cast<double>(rows.size());
  r.rms_position_error_m = std::sqrt(pos2 / n);
  r.rms_force_error_N = std::sqrt(force2 / n);
  r.force_ripple_N = judged ? std::sqrt(ripple2 / static_cast<double>(judged)) : 0.0;
  r.saturated_fraction = static_cast<double>(limited) / n;
  r.lost = rows.back().link.lost;
  r.reordered = rows.back().link.reordered;
  r.foreign = rows.back().link.foreign;
  r.link_drops = rows.back().link.drops;
  r.received = rows.back().link.received;
  r.stable = r.max_energy_generated_J < kUnstableEnergy_J && r.force_ripple_N < kUnstableRipple_N;
  return r;
}

bool link_as_asked(const TeleopRun& run, double asked, double burst) {
  const double packets = static_cast<double>(run.received + run.lost);
  const double expected = asked * packets;
  const double allowed = expected + 0.01 * packets + 10.0 + 3.0 * std::sqrt(expected * std::max(1.0, burst));
  return run.link_drops == 0 && static_cast<double>(run.lost) <= allowed;
}

namespace {

struct Ran {
  TeleopRun figures;
  std::vector<double> t, axial;  // the displayed force resisting the insertion, for the picture
  std::vector<double> torque;    // the displayed torque's size
  std::string device_left;       // the master's device at the end ("device left at zero force ...")
  bool cut = false;              // a signal ended it before its plan did
};

Image teleop_delay_plot(const std::vector<Ran>& runs, const TeleopDelayOptions& o) {
  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  PlotPanel energy{"energy the link handed the hand (> " + std::to_string(int(1e3 * kUnstableEnergy_J)) +
                       " mJ: unstable)",
                   "added delay each way [ms]", "[mJ]", {}};
  energy.log_y = true;
  PlotPanel position{"rms position error, needle tip against the master's command", "added delay each way [ms]",
                     "[mm]", {}};
  PlotPanel force{o.remote ? "rms force error, displayed against the newest the link brought (slaves in processes)"
                            : "rms force error, displayed against what the slave returns",
                  "added delay each way [ms]", "[N]", {}};
  PlotPanel ripple{"displayed force above 20 Hz (a buzz)", "added delay each way [ms]", "[N]", {}};
  // the errors' axes span at least what a hand could tell apart (chosen: a
  // millimetre, 0.05 N), so runs a hair apart are not stretched over the panel
  position.min_y_span = 1.0;
  force.min_y_span = ripple.min_y_span = 0.05;
  for (std::size_t c = 0; c < o.channels.size(); ++c) {
    const std::string name = engine::to_string(o.channels[c]);
    const Rgb colour = kPalette[c % kPalette.size()];
    PlotSeries e{name, {}, {}, colour, 3.0}, p{name, {}, {}, colour, 3.0}, f{name, {}, {}, colour, 3.0},
        q{name, {}, {}, colour, 3.0};
    for (const Ran& r : runs) {
      if (r.figures.channel != o.channels[c]) continue;
      e.x.push_back(r.figures.delay_ms);
      // a log axis: at least a microjoule, so a run that handed nothing is drawn at its floor
      e.y.push_back(std::max(1e-3, 1e3 * r.figures.max_energy_generated_J));
      p.x.push_back(r.figures.delay_ms);
      p.y.push_back(1e3 * r.figures.rms_position_error_m);
      f.x.push_back(r.figures.delay_ms);
      f.y.push_back(r.figures.rms_force_error_N);
      q.x.push_back(r.figures.delay_ms);
      q.y.push_back(r.figures.force_ripple_N);
    }
    for (PlotSeries* s : {&e, &p, &f, &q}) {
      PlotSeries dots = *s;
      dots.mark = PlotSeries::Mark::kDot;
      dots.label.clear();
      (s == &e ? energy : s == &p ? position : s == &f ? force : ripple).series.push_back(*s);
      (s == &e ? energy : s == &p ? position : s == &f ? force : ripple).series.push_back(dots);
    }
  }
  std::vector<PlotPanel> panels{energy, position, force, ripple};
  // every signal the hand gets, at the longest delay: the force and the torque
  const double longest = *std::max_element(o.delays_ms.begin(), o.delays_ms.end());
  PlotPanel timeline{"displayed force resisting the insertion, " + std::to_string(int(longest)) + " ms each way",
                     "time [s]", "[N]", {}};
  PlotPanel torque{"displayed torque, " + std::to_string(int(longest)) + " ms each way", "time [s]", "[mN m]", {}};
  timeline.fit_from_x = torque.fit_from_x = kStartTransient_s;
  torque.min_y_span = kFigureMinSpan_mN;
  for (std::size_t c = 0; c < o.channels.size(); ++c)
    for (const Ran& r : runs) {
      if (r.figures.channel != o.channels[c] || r.figures.delay_ms != longest) continue;
      const Rgb colour = kPalette[c % kPalette.size()];
      timeline.series.push_back(PlotSeries{engine::to_string(o.channels[c]), r.t, r.axial, colour});
      std::vector<double> mNm(r.torque.size());
      for (std::size_t i = 0; i < mNm.size(); ++i) mNm[i] = 1e3 * r.torque[i];
      torque.series.push_back(PlotSeries{engine::to_string(o.channels[c]), r.t, mNm, colour});
    }
  panels.push_back(timeline);
  panels.push_back(torque);
  return engine::render_plot(panels, 1200, 2100);
}

// a number as the command line takes it: decimal, no exponent
std::string decimal(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6f", v);
  std::string t = text;
  while (t.size() > 1 && t.back() == '0') t.pop_back();
  if (t.back() == '.') t.pop_back();
  return t;
}

// a run's own files beside the experiment's: its session's rows (--session-csv), its slave's log (--remote)
std::string run_file(const char* kind, engine::ChannelKind channel, double delay, const char* ext) {
  char name[96];
  std::snprintf(name, sizeof name, "%s_%s_%gms.%s", kind, engine::to_string(channel), delay, ext);
  return name;
}
std::string session_csv_name(engine::ChannelKind channel, double delay) {
  return run_file("session", channel, delay, "csv");
}
std::string slave_log_name(engine::ChannelKind channel, double delay) {
  return run_file("teleop_slave", channel, delay, "log");
}

// the settings every run's session shares, here or with a remote slave
SessionOptions run_options(const TeleopDelayOptions& o, engine::ChannelKind channel, double delay, double seconds,
                           const scenes::SceneKind& kind) {
  SessionOptions so;
  so.config = o.config;
  so.duration = from_seconds(seconds);
  so.keep_every = 1;
  so.write_csv = o.session_csv;
  so.record_csv = o.config.out / session_csv_name(channel, delay);
  so.kind = &kind;
  const double scheme = o.scheme == "coupled" ? 1.0 : 0.0;
  so.adjust_settings = [scheme](scenes::SceneSettings& s) { s.set(*s.find("teleoperation.scheme"), scheme); };
  return so;
}

scenes::TeleopLinkOptions link_of(const TeleopDelayOptions& o, engine::ChannelKind channel, double delay) {
  scenes::TeleopLinkOptions link;
  link.channel = o.channel;
  link.channel.kind = channel;
  link.impairment = o.impairment;
  link.impairment.delay_s = 1e-3 * delay;
  return link;
}

Ran ran_of(const std::vector<engine::HapticSnapshot>& rows, const TeleopDelayOptions& o, engine::ChannelKind channel,
           double delay) {
  Ran ran;
  ran.figures = judge_teleop_run(rows, o.config.rate_hz, o.remote);
  ran.figures.delay_ms = delay;
  ran.figures.channel = channel;
  for (const engine::HapticSnapshot& s : rows) {
    ran.t.push_back(s.t_s);
    ran.axial.push_back(resisting(s).shown_N);
    ran.torque.push_back(s.torque_Nm.norm());
  }
  return ran;
}

// both ends in this process, on the simulated clock
bool run_here(const TeleopDelayOptions& o, engine::ChannelKind channel, double delay, double seconds, Ran& ran,
              std::string& error) {
  const scenes::SceneKind kind = scenes::teleop_kind(*scenes::find_scene(scenes::NeedleScene::kName),
                                                     link_of(o, channel, delay));
  SessionOptions so = run_options(o, channel, delay, seconds, kind);
  so.clock = "simulated";
  const scenes::NeedlePlan plan = o.plan;
  so.script_for = [plan](scenes::Scene& scene) {
    return scenes::needle_player(static_cast<scenes::NeedleScene&>(static_cast<scenes::TeleopScene&>(scene).slave()),
                                 plan);
  };
  Session session(so);
  const bool ran_ok = session.open(scenes::NeedleScene::kName, o.device, error) && session.run_to_end(error);
  session.close();
  const std::string device_left = session.exit_line();
  if (ran_ok) ran = ran_of(session.kept(), o, channel, delay);
  ran.device_left = device_left;
  ran.cut = session.cut_short();
  return ran_ok;
}

// A slave's process (`falconry teleop slave`), its output to a log; ended
// (SIGTERM, then SIGKILL if it has not gone in 5 s) at the latest when this
// goes, and by the system with SIGTERM if this process dies first.
class SlaveProcess {
 public:
  SlaveProcess(const std::filesystem::path& program, const std::vector<std::string>& args,
               const std::filesystem::path& log, std::string& error) {
    if (access(program.c_str(), X_OK) != 0) {
      error = "cannot run the slave's program " + program.string() + " (" + std::strerror(errno) + ")";
      return;
    }
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
      error = "cannot write the slave's log " + log.string() + " (" + std::strerror(errno) + ")";
      return;
    }
    std::vector<char*> argv{const_cast<char*>(program.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    pid_t pid = fork();
    if (pid == 0) {
      // the child: only what is safe between fork and exec
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);  // the parent went before the line above
      dup2(fd, 1);
      dup2(fd, 2);
      execve(program.c_str(), argv.data(), environ);
      _exit(127);
    }
    ::close(fd);
    if (pid < 0) {
      error = std::string("cannot start the slave: ") + std::strerror(errno);
      return;
    }
    pid_ = pid;
  }
  ~SlaveProcess() { (void)stop(); }
  SlaveProcess(const SlaveProcess&) = delete;
  SlaveProcess& operator=(const SlaveProcess&) = delete;
  bool started() const { return pid_ > 0; }
  // its exit code once it has ended, or -1 while it runs (128 + the signal when one ended it)
  int poll() {
    if (pid_ <= 0 || code_ >= 0) return code_;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return code_;
  }
  // asks it to end (SIGTERM, as Ctrl-C would), waits up to 5 s, then kills it
  int stop() {
    if (pid_ <= 0 || poll() >= 0) return code_;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 500 && poll() < 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (poll() < 0) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      code_ = 128 + SIGKILL;
      killed_ = true;
    }
    return code_;
  }
  // how it ended, in words: "exited 1", "was killed by signal 9", "did not end when asked and was killed"
  std::string how() const {
    if (killed_) return "did not end within 5 s of being asked (stopped, or stuck) and was killed";
    if (code_ > 128) return "was killed by signal " + std::to_string(code_ - 128);
    return "exited " + std::to_string(code_);
  }

 private:
  pid_t pid_ = -1;
  int code_ = -1;
  bool killed_ = false;
};

// the master here, on the real clock; the slave `o.program teleop slave` in
// a process of its own, over DDS on the loopback interface
bool run_remote(const TeleopDelayOptions& o, engine::ChannelKind channel, double delay, double seconds, int index,
                Ran& ran, std::string& error) {
  const scenes::TeleopLinkOptions link_options = link_of(o, channel, delay);
  engine::net::DdsOptions dds;
  dds.domain = o.domain;
  dds.loopback = true;
  dds.topic_namespace = "falconry_teleop_delay_" + std::to_string(getpid()) + "_" + std::to_string(index);
  dds.deadline = link_options.channel.deadline;
  dds.tick_period = engine::tick_period(o.config.rate_hz);
  const auto link = engine::net::DdsEndpoint::open(engine::net::DdsEndpoint::Role::kMaster, dds, error);
  if (!link) return false;
  TeleopOptions mine;
  mine.config = o.config;
  mine.scene = scenes::NeedleScene::kName;
  mine.link = link_options;
  const engine::Impairment& imp = link_options.impairment;
  std::vector<std::string> args{"--rate", decimal(o.config.rate_hz)};
  if (!o.config_file.empty()) args.insert(args.end(), {"--config", o.config_file.string()});
  args.insert(args.end(),
              {"teleop", "slave", "--scene", mine.scene, "--loopback", "--domain", std::to_string(dds.domain),
               "--namespace", dds.topic_namespace, "--channel", engine::to_string(channel), "--deadline-ms",
               decimal(1e3 * to_seconds(dds.deadline)), "--duration", decimal(seconds + 60.0), "--delay-ms",
               decimal(1e3 * imp.delay_s), "--jitter-ms", decimal(1e3 * imp.jitter_s), "--loss", decimal(imp.loss),
               "--reorder", decimal(imp.reorder)});
  // what shapes another setting, only with it (the slave refuses it otherwise)
  if (channel == engine::ChannelKind::kWave)
    args.insert(args.end(), {"--wave-impedance", decimal(link_options.channel.wave_impedance_N_s_m)});
  if (imp.loss > 0.0) args.insert(args.end(), {"--loss-burst", decimal(imp.loss_burst)});
  if (imp.reorder > 0.0) args.insert(args.end(), {"--reorder-ms", decimal(1e3 * imp.reorder_s)});
  const std::filesystem::path log = o.config.out / slave_log_name(channel, delay);
  SlaveProcess slave(o.program, args, log, error);
  if (!slave.started()) return false;
  // until the slave announces itself (discovery on loopback takes well under a second)
  engine::net::SessionInfo theirs;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!link->peer(theirs)) {
    if (slave.poll() >= 0) {
      error = "the slave " + slave.how() + " before it answered; its output is in " + log.string();
      return false;
    }
    if (std::chrono::steady_clock::now() > until || interrupted()) {
      error = "no slave answered in 20 s; its output is in " + log.string();
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (const std::string why = engine::net::mismatch(teleop_session_info(mine, "master", "running"), theirs);
      !why.empty()) {
    error = why;
    return false;
  }
  link->announce(teleop_session_info(mine, "master", "running"));
  const scenes::SceneKind kind =
      scenes::remote_master_kind(*scenes::find_scene(scenes::NeedleScene::kName), *link, link_options);
  SessionOptions so = run_options(o, channel, delay, seconds, kind);
  const scenes::NeedlePlan plan = o.plan;
  // the operator plans in the scene's copy beside the master, which takes its home as the slave's does
  so.script_for = [plan](scenes::Scene& scene) {
    return scenes::needle_player(
        static_cast<scenes::NeedleScene&>(static_cast<scenes::RemoteMasterScene&>(scene).shown()), plan);
  };
  Session session(so);
  if (!session.open(scenes::NeedleScene::kName, o.device, error) ||
      session.wait_started() != SessionPhase::kRunning) {
    if (error.empty()) error = session.message();
    session.close();
    ran.device_left = session.exit_line();
    return false;
  }
  // to the run's end, or until the slave goes, stops answering or has a
  // second on its topics (a run without its one slave measures nothing)
  bool slave_gone = false, silent = false, second = false;
  while (session.running() && !interrupted() && !slave_gone && !silent && !second) {
    slave_gone = slave.poll() >= 0;
    if (const engine::HapticSnapshot* now = session.latest()) {
      silent = now->link.received > 0 && !now->link.up && now->link.age_s > kSlaveSilence_s;
      second = now->link.foreign > 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const engine::LinkFigures seen = session.latest() ? session.latest()->link : engine::LinkFigures{};
  // a signal that comes once the plan has ended cut nothing
  const bool cut = interrupted() && session.running();
  session.close();
  ran.device_left = session.exit_line();
  link->announce(teleop_session_info(mine, "master", "leaving"));
  if (slave_gone) {
    error = "the slave " + slave.how() + " during the run; its output is in " + log.string();
    return false;
  }
  auto second_slave = [&](std::uint64_t ignored) {
    return "a second slave answered on domain " + std::to_string(dds.domain) + " under rt/" + dds.topic_namespace +
           "/ (" + std::to_string(ignored) + " of its packets ignored): stop it, and run the experiment again";
  };
  if (silent || second) {
    (void)slave.stop();
    // (from here the slave, the link and this machine look alike: any of them may have stalled)
    error = silent ? "nothing came from the slave for " + decimal(kSlaveSilence_s) +
                         " s (the slave, the link or this machine stalled: a busy machine can); the slave was then "
                         "stopped and " + slave.how()
                   : second_slave(seen.foreign);
    error += "; the slave's output is in " + log.string();
    return false;
  }
  if (slave.stop() != 0 && !interrupted()) {
    error = "the slave " + slave.how() + " at the run's end; its output is in " + log.string();
    return false;
  }
  if (session.kept().empty()) {
    error = "the run recorded nothing";
    return false;
  }
  const std::string device_left = ran.device_left;
  ran = ran_of(session.kept(), o, channel, delay);
  ran.device_left = device_left;
  ran.cut = cut;
  ran.figures.link_as_asked = link_as_asked(ran.figures, imp.loss, imp.loss_burst);
  const engine::LinkFigures& l = session.kept().back().link;
  if (l.foreign > 0) {
    error = second_slave(l.foreign);
    return false;
  }
  return true;
}

}  // namespace

int run_teleop_delay(const TeleopDelayOptions& o, std::ostream& out, std::ostream& err) {
  if (o.delays_ms.empty() || o.channels.empty()) {
    err << "falconry: give at least one delay (--delays) and one channel (--channel)\n";
    return 2;
  }
  for (double d : o.delays_ms)
    if (!(d >= 0.0 && d <= 1000.0)) {
      err << "falconry: each of --delays must be 0 to 1000 ms (got " << d << ")\n";
      return 2;
    }
  if (o.scheme != "uncoupled" && o.scheme != "coupled") {
    err << "falconry: --scheme must be uncoupled or coupled (got '" << o.scheme << "')\n";
    return 2;
  }
  if (!engine::ChannelSettings::wave_impedance_in_range(o.channel.wave_impedance_N_s_m)) {
    err << "falconry: --wave-impedance must be " << engine::ChannelSettings::kMinWaveImpedance_N_s_m << " to "
        << engine::ChannelSettings::kMaxWaveImpedance_N_s_m << " N s/m\n";
    return 2;
  }
  for (std::size_t i = 0; i < o.delays_ms.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.delays_ms[i] == o.delays_ms[j]) {
        err << "falconry: --delays gives " << o.delays_ms[i] << " twice; give each delay once\n";
        return 2;
      }
  for (std::size_t i = 0; i < o.channels.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.channels[i] == o.channels[j]) {
        err << "falconry: --channel gives " << engine::to_string(o.channels[i]) << " twice; give each channel once\n";
        return 2;
      }
  if (const std::string bad = o.impairment.check(); !bad.empty()) {
    err << "falconry: " << bad << '\n';
    return 2;
  }
  // across processes the plan starts once the slave has answered and the scene has homed (at most a second)
  const double seconds = scenes::needle_plan_seconds(o.plan) + 0.5 + (o.remote ? 1.0 : 0.0);
  if (seconds > max_kept_duration_s(o.config.rate_hz)) {
    err << "falconry: " << o.plan.penetrations << " insertions take " << seconds
        << " s, more than an experiment keeps at " << o.config.rate_hz << " Hz; give fewer --penetrations\n";
    return 2;
  }
  if (Status s = make_run_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  // every file a run writes, before the first run: a folder in place of the last one's is found now, not then
  std::vector<std::string> names{kTeleopDelayCsv, kTeleopDelayPlot};
  for (engine::ChannelKind channel : o.channels)
    for (double delay : o.delays_ms) {
      if (o.session_csv) names.push_back(session_csv_name(channel, delay));
      if (o.remote) names.push_back(slave_log_name(channel, delay));
    }
  std::vector<const char*> name_ptrs;
  for (const std::string& n : names) name_ptrs.push_back(n.c_str());
  if (Status s = check_output_names(o.config.out, name_ptrs); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  out << "experiment: needle insertion across a link, " << o.scheme << " scheme, " << o.plan.penetrations
      << (o.plan.penetrations == 1 ? " insertion (" : " insertions (") << seconds << (o.remote ? " s of real time" : " s of simulated time") << ") on "
      << o.device << " for each of " << o.channels.size() * o.delays_ms.size() << " runs"
      << (o.remote ? ", each slave a process of its own over DDS (loopback, domain " + std::to_string(o.domain) + ")"
                   : std::string())
      << "; link: "
      << (o.impairment.any() ? o.impairment.describe() : std::string("no impairment beyond the delay")) << '\n';
  out << "channel  delay [ms]  stable  energy handed [mJ]  rms position [mm]  rms force [N]  ripple [N]  "
         "saturated  deepest [mm]  lost\n"
      << std::flush;
  std::vector<Ran> runs;
  int index = 0;
  // a run that failed, or that a signal cut short, ends the experiment: its
  // row is left out (it measured part of a run), the rows before it are written
  int code = 0;
  for (engine::ChannelKind channel : o.channels) {
    for (double delay : o.delays_ms) {
      Ran ran;
      std::string error;
      const bool ran_ok = o.remote ? run_remote(o, channel, delay, seconds, ++index, ran, error)
                                   : run_here(o, channel, delay, seconds, ran, error);
      if (interrupted() && (!ran_ok || ran.cut)) {
        out << "stopped by a signal during " << engine::to_string(channel) << " at " << delay
            << " ms: that run is left out\n";
        out << (ran.device_left.empty() ? "no device was opened" : ran.device_left) << '\n';
        code = 130;
        break;
      }
      if (!ran_ok) {
        err << "falconry: " << engine::to_string(channel) << " at " << delay << " ms: " << error << '\n';
        out << (ran.device_left.empty() ? "no device was opened" : ran.device_left) << '\n';
        code = 2;
        break;
      }
      const TeleopRun& r = ran.figures;
      char line[256];
      std::snprintf(line, sizeof line, "%-7s  %10g  %6s  %18.2f  %17.2f  %13.3f  %10.3f  %9.3f  %12.1f  %4llu\n",
                    engine::to_string(channel), delay, r.stable ? "yes" : "NO", 1e3 * r.max_energy_generated_J,
                    1e3 * r.rms_position_error_m, r.rms_force_error_N, r.force_ripple_N, r.saturated_fraction,
                    1e3 * r.deepest_m, static_cast<unsigned long long>(r.lost));
      out << line;
      if (!r.link_as_asked)
        out << "         ^ the real link went down " << r.link_drops << " time" << (r.link_drops == 1 ? "" : "s")
            << " and lost " << r.lost << " of " << r.received + r.lost << " packets: more than was asked\n";
      out << std::flush;
      runs.push_back(std::move(ran));
      if (interrupted()) {  // after the run's plan had ended: its row stands, the next runs do not start
        out << "stopped by a signal after " << engine::to_string(channel) << " at " << delay
            << " ms: its row is kept\n";
        code = 130;
        break;
      }
    }
    if (code != 0) break;
  }
  // every run's master device, at its end (each an emulated one the scripted operator held)
  std::size_t at_zero = 0;
  for (const Ran& r : runs) {
    if (r.device_left.rfind("device left at zero force", 0) == 0) ++at_zero;
    else err << "falconry: " << engine::to_string(r.figures.channel) << " at " << r.figures.delay_ms
             << " ms: " << r.device_left << '\n';
  }
  if (at_zero < runs.size()) code = 2;
  // rows whose link was not the one asked for are written, marked, and said
  const auto off = std::count_if(runs.begin(), runs.end(), [](const Ran& r) { return !r.figures.link_as_asked; });
  if (off > 0) {
    err << "falconry: " << off << " of the " << runs.size() << " runs had a real link that went down or lost more "
        << "than was asked (a busy machine stalls the link's threads): their rows say link_as_asked 0 and measured "
        << "that link, not only the delay; run them again on a quieter machine\n";
    code = 2;
  }
  else if (!runs.empty()) out << "devices: each of the " << runs.size() << " runs left its device at zero force\n";
  const std::size_t planned = o.channels.size() * o.delays_ms.size();
  if (runs.empty()) {
    out << "no run ended: nothing written\n";
    return code;
  }
  if (runs.size() < planned)
    out << runs.size() << " of the " << planned << " runs ended; their rows are written\n";
  const char* header =
      "delay_ms,channel,scheme,stable,max_energy_generated_J,rms_position_error_m,rms_force_error_N,"
      "saturated_fraction,force_ripple_N,peak_force_N,deepest_m,lost,reordered,foreign,link_drops,slave_faults,"
      "link_as_asked,slave\n";
  const Status s = engine::write_figure_and_csv(
      o.config.out / kTeleopDelayPlot, teleop_delay_plot(runs, o), o.config.out / kTeleopDelayCsv, header,
      runs.size(), [&](std::ostream& f, std::size_t i) {
        const TeleopRun& r = runs[i].figures;
        f << r.delay_ms << ',' << engine::to_string(r.channel) << ',' << o.scheme << ',' << (r.stable ? 1 : 0) << ','
          << r.max_energy_generated_J << ',' << r.rms_position_error_m << ',' << r.rms_force_error_N << ','
          << r.saturated_fraction << ',' << r.force_ripple_N << ',' << r.peak_force_N << ',' << r.deepest_m << ','
          << r.lost << ',' << r.reordered << ',' << r.foreign << ',' << r.link_drops << ',' << r.slave_faults << ','
          << (r.link_as_asked ? 1 : 0) << ','
          << (r.remote ? "process" : "here")
          << '\n';
      },
      out);
  if (!s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  // a signal after the last run: its rows are all written (writing is not cut short), and it is said
  if (code == 0 && interrupted()) {
    out << "stopped by " << interrupting_signal() << " as the results were written; every row and the picture "
        << "are written whole\n";
    code = 130;
  }
  return code;
}

}  // namespace falconry::app
