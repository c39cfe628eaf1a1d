#include "app/teleop_command.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>

#include "app/session.hpp"
#include "app/window_app.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/haptic_runtime.hpp"
#include "scenes/registry.hpp"
#include "scenes/teleop/remote_scenes.hpp"

namespace falconry::app {

namespace {

using engine::net::DdsEndpoint;
using engine::net::SessionInfo;

// Watches the other end's session state from its own thread: says when it
// comes and goes, and ends the run (a SIGTERM to ourselves, which every run
// obeys at zero force) when it cannot work with this one.
class PeerWatch {
 public:
  PeerWatch(DdsEndpoint& link, SessionInfo mine, std::ostream& out, std::ostream& err)
      : link_(link), mine_(std::move(mine)), out_(out), err_(err), thread_([this] { run(); }) {}
  ~PeerWatch() {
    stop_ = true;
    thread_.join();
  }
  bool mismatched() const { return mismatched_; }
  bool seen() const { return seen_; }
  // seen, and its session state says it can work with this end
  bool matched() const { return matched_; }

 private:
  void run() {
    std::string last_state;
    while (!stop_) {
      SessionInfo theirs;
      if (link_.peer(theirs)) {
        if (!seen_) {
          out_ << "teleop: the " << theirs.role << " is there (" << to_string(theirs.channel) << " channel, "
               << theirs.rate_hz << " Hz" << (theirs.scene.empty() ? std::string() : ", scene " + theirs.scene)
               << ")\n"
               << std::flush;
          seen_ = true;
        }
        if (const std::string why = engine::net::mismatch(mine_, theirs); !why.empty() && !mismatched_) {
          err_ << "falconry: " << why << '\n' << std::flush;
          mismatched_ = true;
          std::raise(SIGTERM);
        }
        matched_ = !mismatched_;
        if (theirs.state != last_state && theirs.state == "leaving")
          out_ << "teleop: the " << theirs.role << " has left\n" << std::flush;
        if (theirs.state != last_state && theirs.state == "starting")
          out_ << "teleop: the " << theirs.role << " is starting its device\n" << std::flush;
        last_state = theirs.state;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  DdsEndpoint& link_;
  SessionInfo mine_;
  std::ostream& out_;
  std::ostream& err_;
  std::atomic<bool> stop_{false}, mismatched_{false}, seen_{false}, matched_{false};
  std::thread thread_;
};

// Says when the link goes down and comes back (the status line says how it is once a second).
class LinkWatch {
 public:
  LinkWatch(const char* me, const char* other, Nanos deadline, std::ostream& out)
      : me_(me), other_(other), deadline_ms_(1e3 * to_seconds(deadline)), out_(out) {}
  void see(const engine::LinkFigures& l) {
    if (l.up && !up_) {
      out_ << "teleop " << me_ << ": the link is up" << (l.sessions > 1 ? " again, a new " + std::string(other_) : "")
           << (ever_ ? std::string() : "") << '\n'
           << std::flush;
      ever_ = true;
    } else if (!l.up && up_) {
      out_ << "teleop " << me_ << ": the link is down: nothing from the " << other_ << " for " << deadline_ms_
           << " ms (" << (std::string(me_) == "master" ? "no force" : "holding the pose") << ")\n"
           << std::flush;
    }
    up_ = l.up;
  }

 private:
  const char* me_;
  const char* other_;
  double deadline_ms_;
  std::ostream& out_;
  bool up_ = false, ever_ = false;
};

std::string link_summary(const engine::LinkFigures& l, const char* other) {
  char line[320];
  std::snprintf(line, sizeof line,
                "link: %llu packets from the %s, %llu lost, %llu reordered, down %llu time%s; delay %.2f ms "
                "(half the round trip), jitter %.3f ms",
                static_cast<unsigned long long>(l.received), other, static_cast<unsigned long long>(l.lost),
                static_cast<unsigned long long>(l.reordered), static_cast<unsigned long long>(l.drops),
                l.drops == 1 ? "" : "s", 1e3 * std::max(0.0, l.delay_s), 1e3 * l.jitter_s);
  return line;
}

int run_slave(const TeleopOptions& o, DdsEndpoint& link, std::ostream& out, std::ostream& err) {
  const scenes::SceneKind* base = scenes::find_scene(o.scene);
  const scenes::SceneKind kind = scenes::remote_slave_kind(*base, link, o.link);
  const std::unique_ptr<scenes::SceneSettings> settings = kind.defaults();
  if (Status s = load_scene_settings(kind, o.config, *settings); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  std::unique_ptr<scenes::Scene> scene = settings->make();
  scenes::LinkDevice device;
  RealTimeClock clock;
  engine::RuntimeOptions ro;
  ro.rate_hz = o.config.rate_hz;
  ro.limits = o.config.limits;
  ro.request_realtime = true;
  ro.cpu = o.config.haptic_cpu;
  if (o.duration_s > 0.0) ro.duration = from_seconds(o.duration_s);
  std::unique_ptr<engine::Recorder> recorder;
  if (o.record) {
    Status rs;
    recorder = std::make_unique<engine::Recorder>(o.config.out / "teleop_slave.csv", scenes::session_fields(kind, *scene), rs);
    if (!rs) {
      err << "falconry: " << rs.message() << '\n';
      return 2;
    }
  }
  engine::HapticRuntime runtime(clock, device, *scene, ro);
  (void)device.start(clock, {});
  runtime.start(recorder.get());
  link.announce(teleop_session_info(o, "slave", "running"));
  out << "teleop slave: " << scene->title() << " on domain " << o.dds.domain << ", topics under rt/"
      << o.dds.topic_namespace << "/, " << o.config.rate_hz << " Hz; link impairment "
      << o.link.impairment.describe() << "; waiting for the master (Ctrl-C ends)\n"
      << std::flush;
  int code = 0;
  std::uint64_t params_taken = 0, params_refused = 0;
  {
    PeerWatch watch(link, teleop_session_info(o, "slave", "running"), out, err);
    LinkWatch changes("slave", "master", o.link.channel.deadline, out);
    std::vector<std::string> keys;
    std::vector<double> values;
    auto next = std::chrono::steady_clock::now();
    while (runtime.running() && !interrupted()) {
      next += std::chrono::seconds(1);
      while (std::chrono::steady_clock::now() < next && runtime.running() && !interrupted()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const engine::HapticSnapshot& now = runtime.latest();
        changes.see(now.link);
        // the master's gain set, by key over the values in effect, through
        // the runtime's inbox as any gain change goes (taken between ticks),
        // once the master is known to match this end (a refused one's is not applied)
        if (watch.matched() && now.link.peer_session != 0 &&
            link.take_params(now.link.peer_session, keys, values, params_refused)) {
          runtime.publish_params(scenes::apply_by_key(*scene, now.params, keys, values));
          ++params_taken;
        }
      }
      const engine::HapticSnapshot& s = runtime.latest();
      out << "teleop slave: " << scenes::link_line(s.link) << '\n' << std::flush;
    }
    if (watch.mismatched()) code = 2;
  }
  // why it ends, for whoever reads its log (an experiment ends its slaves
  // with SIGTERM; a refused master ends the run with its own, said above):
  // its last line, after the summaries
  std::string why;
  if (code == 2) why = "stopped: the master does not match this end (above)";
  else if (interrupted()) why = std::string("stopped by ") + interrupting_signal();
  else if (o.duration_s > 0.0) {
    std::ostringstream ran;
    ran << "its --duration of " << o.duration_s << " s ran out";
    why = ran.str();
  }
  link.announce(teleop_session_info(o, "slave", "leaving"));
  runtime.stop();
  out << runtime_report(runtime, false);
  const engine::HapticSnapshot& s = runtime.latest();
  out << "teleop slave: " << link_summary(s.link, "master") << '\n';
  if (s.link.foreign) {
    err << "falconry: a second master sent on domain " << o.dds.domain << " under rt/" << o.dds.topic_namespace
        << "/ (" << s.link.foreign << " of its packets ignored): stop it, or give each pair its own --namespace\n";
    code = 2;
  }
  out << "teleop slave: " << params_taken << " parameter set" << (params_taken == 1 ? "" : "s")
      << " from the master applied\n";
  if (params_refused)
    out << "teleop slave: " << params_refused << " parameter set" << (params_refused == 1 ? "" : "s")
        << " from another master refused\n";
  if (recorder) {
    const Status rs = recorder->stop();
    out << "wrote " << recorder->written() << " rows to " << (o.config.out / "teleop_slave.csv").string() << '\n';
    if (!rs) {
      err << "falconry: " << rs.message() << '\n';
      code = 2;
    }
  }
  if (!why.empty()) out << "teleop slave: " << why << '\n';
  return code;
}

int finish_master(const TeleopOptions& o, DdsEndpoint& link, const PeerWatch& watch, const engine::LinkFigures& last,
                  int code, std::ostream& out, std::ostream& err);

int run_master(const TeleopOptions& o, DdsEndpoint& link, std::ostream& out, std::ostream& err) {
  const scenes::SceneKind* base = scenes::find_scene(o.scene);
  const scenes::SceneKind kind = scenes::remote_master_kind(*base, link, o.link);
  // "starting" while the device comes up (homing takes seconds), "running" once its loop runs
  link.announce(teleop_session_info(o, "master", o.headless ? "starting" : "running"));
  PeerWatch watch(link, teleop_session_info(o, "master", "running"), out, err);
  out << "teleop master: " << o.scene << " on a remote slave, domain " << o.dds.domain << ", topics under rt/"
      << o.dds.topic_namespace << "/, the " << to_string(o.link.channel.kind) << " channel; link impairment "
      << o.link.impairment.describe() << '\n'
      << std::flush;
  int code = 0;
  engine::LinkFigures last{};
  // says when the link goes down and comes back: from the window's frames, or the headless status thread
  LinkWatch changes("master", "slave", o.link.channel.deadline, out);
  if (!o.headless) {
    WindowOptions w;
    w.config = o.config;
    w.scene = o.scene;
    w.device = o.device;
    w.kind = &kind;
    w.frames = o.frames;
    w.screenshot = o.screenshot;
    w.duration_s = o.duration_s;
    if (o.record) w.record = o.config.out / "teleop_master.csv";
    w.each_frame = [&](const engine::HapticSnapshot& s) {
      changes.see(s.link);
      last = s.link;
    };
    code = run_window(w, out, err);
    if (code != kNoDisplay) return finish_master(o, link, watch, last, code, out, err);
    out << "teleop master: no display; running headless (--headless says so)\n";
  }
  SessionOptions so;
  so.config = o.config;
  so.kind = &kind;
  so.duration = o.duration_s > 0.0 ? from_seconds(o.duration_s) : Nanos::max();
  so.keep_every = 0;
  so.write_csv = o.record;
  so.record_csv = o.config.out / "teleop_master.csv";
  if (o.record) so.keep_every = 1000;
  if (o.operator_kind == "still") so.script = [](double) { return devices::HandPose(); };
  else so.script = teleop_strokes(kTeleopStrokeDepth_m);
  Session session(so);
  std::string error;
  if (!session.open(o.scene, o.device, error)) {
    err << "falconry: " << error << '\n';
    link.announce(teleop_session_info(o, "master", "leaving"));
    return 2;
  }
  if (session.wait_started() != SessionPhase::kRunning) {
    // a refused slave stopped the homing: the refusal is the reason, and it is said above
    if (!watch.mismatched()) {
      err << "falconry: " << session.message() << '\n';
    } else {
      session.close();
      out << "teleop master: " << session.exit_line() << '\n';
    }
    link.announce(teleop_session_info(o, "master", "leaving"));
    // a signal that stopped the homing is an interrupted run (130), as everywhere else
    return !watch.mismatched() && interrupted() ? 130 : 2;
  }
  link.announce(teleop_session_info(o, "master", "running"));
  std::thread status([&] {
    auto next = std::chrono::steady_clock::now();
    while (session.running()) {
      next += std::chrono::seconds(1);
      while (std::chrono::steady_clock::now() < next && session.running()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (const engine::HapticSnapshot* s = session.latest()) changes.see(s->link);
      }
      if (const engine::HapticSnapshot* s = session.latest()) {
        last = s->link;
        out << "teleop master: " << scenes::link_line(s->link) << "  force " << s->force_N.norm() << " N\n"
            << std::flush;
      }
    }
  });
  code = session.run_and_report(out, err);
  status.join();
  if (o.record) out << "wrote " << session.run_rows() << " rows to " << so.record_csv.string() << '\n';
  return finish_master(o, link, watch, last, code, out, err);
}

// the master's end, window or headless: it leaves, says what the link did and why it failed, if it did
int finish_master(const TeleopOptions& o, DdsEndpoint& link, const PeerWatch& watch, const engine::LinkFigures& last,
                  int code, std::ostream& out, std::ostream& err) {
  link.announce(teleop_session_info(o, "master", "leaving"));
  out << "teleop master: " << link_summary(last, "slave") << '\n';
  if (last.not_followed) {
    err << "falconry: the slave on domain " << o.dds.domain << " under rt/" << o.dds.topic_namespace
        << "/ follows another master (" << last.not_followed
        << " of its packets not used, nothing of them felt): stop the other master, or give each pair its own "
           "--namespace\n";
    if (code == 0) code = 2;
  }
  if (last.foreign) {
    err << "falconry: a second slave answered on domain " << o.dds.domain << " under rt/" << o.dds.topic_namespace
        << "/ (" << last.foreign << " of its packets ignored): stop it, or give each pair its own --namespace\n";
    if (code == 0) code = 2;
  }
  if (!watch.seen()) {
    err << "falconry: no slave answered on domain " << o.dds.domain << " under rt/" << o.dds.topic_namespace
        << "/; start 'falconry teleop slave --domain " << o.dds.domain
        << (o.dds.topic_namespace != engine::net::DdsOptions{}.topic_namespace ? " --namespace " + o.dds.topic_namespace
                                                                               : std::string())
        << (o.dds.loopback ? " --loopback" : "") << (o.scene != "needle" ? " --scene " + o.scene : std::string())
        << "'" << (o.dds.loopback ? "" : " on the other machine")
        << ", and see docs/network.md if it runs and is not found\n";
    if (code == 0) code = 2;
  }
  return watch.mismatched() ? 2 : code;
}

}  // namespace

engine::net::SessionInfo teleop_session_info(const TeleopOptions& o, const std::string& role,
                                             const std::string& state) {
  engine::net::SessionInfo s;
  s.role = role;
  s.state = state;
  s.scene = o.scene;
  s.channel = o.link.channel.kind;
  s.rate_hz = o.config.rate_hz;
  s.wave_impedance_N_s_m = o.link.channel.wave_impedance_N_s_m;
  s.wave_impedance_Nm_s_rad = o.link.channel.wave_impedance_Nm_s_rad;
  s.deadline_s = to_seconds(o.link.channel.deadline);
  return s;
}

devices::PoseTrajectory teleop_strokes(double depth_m) {
  return [depth_m](double t) {
    // held still while the device homes (about 3 s) and a second after, so the scene homes where the strokes start
    constexpr double kHold = 4.0, kStroke = 4.0;
    double z = 0.0;
    if (t > kHold) {
      const double phase = std::fmod(t - kHold, 2.0 * kStroke) / kStroke;  // 0..2
      z = -depth_m * (phase < 1.0 ? phase : 2.0 - phase);
    }
    return devices::HandPose(Vec3(0.0, 0.0, z), Eigen::Quaterniond::Identity());
  };
}

int run_teleop(const TeleopOptions& o, std::ostream& out, std::ostream& err) {
  if (o.role != "master" && o.role != "slave") {
    err << "falconry: teleop takes master or slave (got '" << o.role << "')\n";
    return 2;
  }
  if (!scenes::find_scene(o.scene)) {
    err << "falconry: unknown scene '" << o.scene << "'; the scenes are:";
    for (const std::string& n : scenes::scene_names()) err << ' ' << n;
    err << '\n';
    return 2;
  }
  if (const std::string bad = o.link.impairment.check(); !bad.empty()) {
    err << "falconry: " << bad << '\n';
    return 2;
  }
  const double deadline_ms = 1e3 * to_seconds(o.link.channel.deadline);
  if (!(deadline_ms >= 5.0 && deadline_ms <= 2000.0)) {
    err << "falconry: --deadline-ms must be 5 to 2000\n";
    return 2;
  }
  if (!engine::ChannelSettings::wave_impedance_in_range(o.link.channel.wave_impedance_N_s_m)) {
    err << "falconry: --wave-impedance must be " << engine::ChannelSettings::kMinWaveImpedance_N_s_m << " to "
        << engine::ChannelSettings::kMaxWaveImpedance_N_s_m << " N s/m\n";
    return 2;
  }
  if (!(o.duration_s >= 0.0) || !std::isfinite(o.duration_s)) {
    err << "falconry: --duration must be 0 (until Ctrl-C) or more\n";
    return 2;
  }
  if (o.role == "master" && o.operator_kind != "scripted" && o.operator_kind != "still") {
    err << "falconry: --operator must be scripted or still (got '" << o.operator_kind << "')\n";
    return 2;
  }
  if (o.record) {
    if (Status s = make_run_folder(o.config.out); !s) {
      err << "falconry: " << s.message() << '\n';
      return 2;
    }
    // before a device moves or a window opens
    if (Status s = check_output_names(o.config.out, {o.role == "master" ? "teleop_master.csv" : "teleop_slave.csv"});
        !s) {
      err << "falconry: " << s.message() << '\n';
      return 2;
    }
  }
  std::string error;
  engine::net::DdsOptions dds = o.dds;
  dds.deadline = o.link.channel.deadline;
  dds.tick_period = engine::tick_period(o.config.rate_hz);  // each end's ticks send
  const auto link =
      DdsEndpoint::open(o.role == "master" ? DdsEndpoint::Role::kMaster : DdsEndpoint::Role::kSlave, dds, error);
  if (!link) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  return o.role == "master" ? run_master(o, *link, out, err) : run_slave(o, *link, out, err);
}

}  // namespace falconry::app
