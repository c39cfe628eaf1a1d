#include "app/teleop_delay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "app/needle_experiment.hpp"
#include "app/session.hpp"
#include "core/low_pass.hpp"
#include "engine/plot.hpp"
#include "engine/recorder.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/registry.hpp"
#include "scenes/teleop/teleop_scene.hpp"

namespace falconry::app {

namespace {

// the ripple's band: above what a hand moves at (chosen: 20 Hz)
constexpr double kRippleCutoffHz = 20.0;

}  // namespace

TeleopRun judge_teleop_run(const std::vector<engine::HapticSnapshot>& rows, double rate_hz) {
  TeleopRun r;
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
    force2 += (s.force_N - Eigen::Map<const Vec3>(s.link.slave_force_now_N.data())).squaredNorm();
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
  r.link_drops = rows.back().link.drops;
  r.stable = r.max_energy_generated_J < kUnstableEnergy_J && r.force_ripple_N < kUnstableRipple_N;
  return r;
}

namespace {

struct Ran {
  TeleopRun figures;
  std::vector<double> t, axial;  // the displayed force resisting the insertion, for the picture
  std::vector<double> torque;    // the displayed torque's size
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
  PlotPanel force{"rms force error, displayed against what the slave returns", "added delay each way [ms]", "[N]",
                  {}};
  PlotPanel ripple{"displayed force above 20 Hz (a buzz)", "added delay each way [ms]", "[N]", {}};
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
  if (!(o.channel.wave_impedance_N_s_m >= 0.5 && o.channel.wave_impedance_N_s_m <= 200.0)) {
    err << "falconry: --wave-impedance must be 0.5 to 200 N s/m\n";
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
  const scenes::SceneKind* needle = scenes::find_scene(scenes::NeedleScene::kName);
  const double seconds = scenes::needle_plan_seconds(o.plan) + 0.5;
  if (seconds > max_kept_duration_s(o.config.rate_hz)) {
    err << "falconry: " << o.plan.penetrations << " insertions take " << seconds
        << " s, more than an experiment keeps at " << o.config.rate_hz << " Hz; give fewer --penetrations\n";
    return 2;
  }
  if (Status s = make_run_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  if (Status s = check_output_names(o.config.out, {kTeleopDelayCsv, kTeleopDelayPlot}); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  out << "experiment: needle insertion across a link, " << o.scheme << " scheme, " << o.plan.penetrations
      << " insertions (" << seconds << " s of simulated time) on " << o.device << " for each of "
      << o.channels.size() * o.delays_ms.size() << " runs; link: "
      << (o.impairment.any() ? o.impairment.describe() : std::string("no impairment beyond the delay")) << '\n';
  out << "channel  delay [ms]  stable  energy handed [mJ]  rms position [mm]  rms force [N]  ripple [N]  "
         "saturated  deepest [mm]  lost\n"
      << std::flush;
  std::vector<Ran> runs;
  for (engine::ChannelKind channel : o.channels)
    for (double delay : o.delays_ms) {
      scenes::TeleopLinkOptions link;
      link.channel = o.channel;
      link.channel.kind = channel;
      link.impairment = o.impairment;
      link.impairment.delay_s = 1e-3 * delay;
      const scenes::SceneKind kind = scenes::teleop_kind(*needle, link);
      SessionOptions so;
      so.config = o.config;
      so.clock = "simulated";
      so.duration = from_seconds(seconds);
      so.keep_every = 1;
      so.write_csv = o.session_csv;
      char csv[64];
      std::snprintf(csv, sizeof csv, "session_%s_%gms.csv", engine::to_string(channel), delay);
      so.record_csv = o.config.out / csv;
      so.kind = &kind;
      const scenes::NeedlePlan plan = o.plan;
      so.script_for = [plan](scenes::Scene& scene) {
        return scenes::needle_player(static_cast<scenes::NeedleScene&>(static_cast<scenes::TeleopScene&>(scene).slave()),
                                     plan);
      };
      const double scheme = o.scheme == "coupled" ? 1.0 : 0.0;
      so.adjust_settings = [scheme](scenes::SceneSettings& s) { s.set(*s.find("teleoperation.scheme"), scheme); };
      Session session(so);
      std::string error;
      if (!session.open(scenes::NeedleScene::kName, o.device, error)) {
        err << "falconry: " << error << '\n';
        return 2;
      }
      if (!session.run_to_end(error)) {
        err << "falconry: " << engine::to_string(channel) << " at " << delay << " ms: " << error << '\n';
        return interrupted() ? 130 : 2;
      }
      Ran ran;
      ran.figures = judge_teleop_run(session.kept(), o.config.rate_hz);
      ran.figures.delay_ms = delay;
      ran.figures.channel = channel;
      for (const engine::HapticSnapshot& s : session.kept()) {
        ran.t.push_back(s.t_s);
        ran.axial.push_back(resisting(s).shown_N);
        ran.torque.push_back(s.torque_Nm.norm());
      }
      const TeleopRun& r = ran.figures;
      char line[256];
      std::snprintf(line, sizeof line, "%-7s  %10g  %6s  %18.2f  %17.2f  %13.3f  %10.3f  %9.3f  %12.1f  %4llu\n",
                    engine::to_string(channel), delay, r.stable ? "yes" : "NO", 1e3 * r.max_energy_generated_J,
                    1e3 * r.rms_position_error_m, r.rms_force_error_N, r.force_ripple_N, r.saturated_fraction,
                    1e3 * r.deepest_m, static_cast<unsigned long long>(r.lost));
      out << line << std::flush;
      runs.push_back(std::move(ran));
      if (interrupted()) break;
    }
  const char* header =
      "delay_ms,channel,scheme,stable,max_energy_generated_J,rms_position_error_m,rms_force_error_N,"
      "saturated_fraction,force_ripple_N,peak_force_N,deepest_m,lost,link_drops,slave_faults\n";
  const Status s = engine::write_figure_and_csv(
      o.config.out / kTeleopDelayPlot, teleop_delay_plot(runs, o), o.config.out / kTeleopDelayCsv, header,
      runs.size(), [&](std::ostream& f, std::size_t i) {
        const TeleopRun& r = runs[i].figures;
        f << r.delay_ms << ',' << engine::to_string(r.channel) << ',' << o.scheme << ',' << (r.stable ? 1 : 0) << ','
          << r.max_energy_generated_J << ',' << r.rms_position_error_m << ',' << r.rms_force_error_N << ','
          << r.saturated_fraction << ',' << r.force_ripple_N << ',' << r.peak_force_N << ',' << r.deepest_m << ','
          << r.lost << ',' << r.link_drops << ',' << r.slave_faults << '\n';
      },
      out);
  if (!s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  return interrupted() ? 130 : 0;
}

}  // namespace falconry::app
