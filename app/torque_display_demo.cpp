#include "app/torque_display_demo.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/demo_runs.hpp"
#include "app/needle_experiment.hpp"
#include "app/session.hpp"
#include "engine/recorder.hpp"
#include "scenes/ball_beam/ball_beam.hpp"

namespace falconry::app {

namespace {
constexpr const char* kTorqueDisplayCsv = "torque_display.csv";
constexpr const char* kTorqueDisplayPlot = "torque_display.png";
constexpr const char* kTorqueDisplaySummary = "torque_display_summary.json";
const char* const kHands[2] = {"scripted", "still"};

void measure_run(const std::vector<engine::HapticSnapshot>& rows, TorqueDisplayRun& r) {
  double tau2 = 0.0, hand2 = 0.0, off2 = 0.0;
  std::size_t n = 0, limited = 0;
  for (const engine::HapticSnapshot& s : rows) {
    if (s.t_s < kStartTransient_s) continue;
    ++n;
    tau2 += s.torque_Nm.squaredNorm();
    hand2 += s.operator_torque_Nm.squaredNorm();
    if (s.faults & engine::kFaultLimited) ++limited;
    const auto on = engine::read_view_member(s, &scenes::BallBeamView::ball_on_plate_m);
    off2 += on[0] * on[0] + on[1] * on[1];
  }
  if (n) {
    r.torque_rms_Nm = std::sqrt(tau2 / double(n));
    r.hand_torque_rms_Nm = std::sqrt(hand2 / double(n));
    r.limited_fraction = double(limited) / double(n);
    r.ball_off_centre_rms_m = std::sqrt(off2 / double(n));
  }
  const scenes::BallBeamView last = engine::read_view<scenes::BallBeamView>(rows.back());
  r.falls = last.falls;
  r.best_s = std::max(last.best_s, last.balance_s);
}

// the first gain at which a hand let a ball fall (NaN: it held at every gain)
double first_fall(const TorqueDisplayResult& r, const std::string& hand) {
  for (const TorqueDisplayRun& run : r.runs)
    if (run.hand == hand && run.falls > 0) return run.gain;
  return NAN;
}
}  // namespace

std::vector<const char*> torque_display_outputs() { return {kTorqueDisplayCsv, kTorqueDisplayPlot, kTorqueDisplaySummary}; }

bool run_torque_display(const TorqueDisplayOptions& o, TorqueDisplayResult& r, std::ostream& out, std::string& error) {
  DeviceChoice choice;
  if (Status s = parse_device(o.device, choice); !s) {
    error = s.message();
    return false;
  }
  if (!choice.emulated || choice.kind == DeviceKind::kFalcon) {
    error = "the torque-display demo's players hold an emulated device that turns: --device emulated-falcon-wrist or "
            "emulated-dual-falcon (a single Falcon shows the ball's torque as a force on a lever; on a real device, "
            "try the gain by hand in the window's ball-beam scene)";
    return false;
  }
  const auto bound = std::find_if(scenes::ball_beam_params().begin(), scenes::ball_beam_params().end(),
                                  [](const auto& p) { return p.spec.key == "feel.torque_gain"; });
  for (double g : o.gains) {
    if (!(g >= bound->spec.min && g <= bound->spec.max)) {
      std::ostringstream e;
      e << "a torque display gain must be within " << bound->spec.min << " to " << bound->spec.max << " (got " << g
        << ")";
      error = e.str();
      return false;
    }
  }
  r.device = device_name(choice);
  r.rate_Hz = o.config.rate_hz;
  r.torque_limit_Nm = o.config.limits.max_torque_Nm;
  r.runs.clear();
  for (const char* hand : kHands)
    for (double g : o.gains) r.runs.push_back(TorqueDisplayRun{g, hand});
  out << "demo torque-display: the ball and beam on " << r.device << " at " << r.rate_Hz << " Hz, the torque display "
      << "gain from " << o.gains.front() << " to " << o.gains.back() << " (" << o.gains.size() << " gains), with the "
      << "scripted player and a still hand: " << r.runs.size() << " runs of " << o.seconds << " s of simulated time\n"
      << std::flush;
  SweepTally tally;
  std::vector<std::string> errors(r.runs.size());
  run_two_at_a_time(r.runs.size(), [&](std::size_t i) {
    TorqueDisplayRun& run = r.runs[i];
    if (interrupted()) return;
    SessionOptions so = sweep_session(o.config, o.seconds);
    if (run.hand == "still") so.script = [](double) { return devices::HandPose(); };
    else so.scripted = true;
    const double gain = run.gain;
    so.adjust_settings = [gain](scenes::SceneSettings& s) { s.set(*s.find("feel.torque_gain"), gain); };
    Session session(so);
    std::ostringstream what;
    what << "the " << run.hand << " run at gain " << gain;
    const auto* rows = run_sweep_point(session, scenes::BallBeamScene::kName, o.device, what.str(), tally, errors[i]);
    if (!rows) return;
    measure_run(*rows, run);
    run.done = true;
  });
  const bool ok = finish_sweep(r.runs, errors, r.planned_runs, r.stopped_early, "run", tally, error);
  r.devices_left = tally.said();
  return ok;
}

std::vector<engine::PlotPanel> torque_display_panels(const TorqueDisplayResult& r) {
  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  char title[200];
  if (r.stopped_early)
    std::snprintf(title, sizeof title, "STOPPED EARLY, %zu of %zu runs: the torque the hand gets (%s, %g Hz)",
                  r.runs.size(), r.planned_runs, r.device.c_str(), r.rate_Hz);
  else
    std::snprintf(title, sizeof title, "ball and beam on %s at %g Hz: the torque the hand gets against the display gain",
                  r.device.c_str(), r.rate_Hz);
  PlotPanel torque{title, "torque display gain", "[mN m]", {}};
  PlotPanel limited{"how often the device's torque limit cuts it (% of ticks)", "torque display gain", "[%]", {}};
  PlotPanel falls{"balls fallen in each run, and how far the ball wanders from the centre (cm)", "torque display gain",
                  "[falls; cm]", {}};
  torque.min_y_span = kFigureMinSpan_mN;
  limited.min_y_span = 10.0;
  falls.min_y_span = 2.0;
  for (int h = 0; h < 2; ++h) {
    const std::string hand = kHands[h];
    PlotSeries shown{hand + ": displayed", {}, {}, kPalette[h == 0 ? 0 : 2]}, pushed{hand + ": the hand's", {}, {}, kPalette[h == 0 ? 1 : 4]};
    PlotSeries cut{hand, {}, {}, kPalette[h == 0 ? 0 : 2]}, fell{hand + ": falls", {}, {}, kPalette[h == 0 ? 0 : 2]},
        wander{hand + ": ball off centre, rms", {}, {}, kPalette[h == 0 ? 1 : 4]};
    shown.width = 6.0;  // under the hand's, which at rest pushes back the same
    if (h == 1)  // the still hand's lie at 0, under the scripted's: rings, so they show
      for (PlotSeries* q : {&shown, &pushed, &cut, &fell, &wander}) {
        q->mark = PlotSeries::Mark::kRing;
        q->size = q == &pushed || q == &wander ? 7.0 : 12.0;
      }
    for (const TorqueDisplayRun& run : r.runs) {
      if (run.hand != hand) continue;
      shown.x.push_back(run.gain), shown.y.push_back(1e3 * run.torque_rms_Nm);
      pushed.x.push_back(run.gain), pushed.y.push_back(1e3 * run.hand_torque_rms_Nm);
      cut.x.push_back(run.gain), cut.y.push_back(100.0 * run.limited_fraction);
      fell.x.push_back(run.gain), fell.y.push_back(run.falls);
      wander.x.push_back(run.gain), wander.y.push_back(100.0 * run.ball_off_centre_rms_m);
    }
    torque.series.push_back(shown);
    torque.series.push_back(pushed);
    limited.series.push_back(cut);
    falls.series.push_back(fell);
    falls.series.push_back(wander);
  }
  if (!r.runs.empty()) {
    char label[64];
    std::snprintf(label, sizeof label, "the device's limit, %.0f mN m", 1e3 * r.torque_limit_Nm);
    PlotSeries cap{label, {r.runs.front().gain, r.runs.back().gain},
                   {1e3 * r.torque_limit_Nm, 1e3 * r.torque_limit_Nm}, {120, 120, 120}};
    torque.series.push_back(cap);
  }
  torque.note = "rms after the first second; the scripted player steers the ball round a 7 cm circle,\n"
                "the still hand (rings) holds the plate level over the ball dropped at its centre";
  return {torque, limited, falls};
}

Status write_torque_display(const std::filesystem::path& folder, const TorqueDisplayResult& r, std::ostream& out) {
  const char* header = "gain,hand,torque_rms_Nm,hand_torque_rms_Nm,limited_fraction,ball_off_centre_rms_m,falls,best_s\n";
  Status status = engine::write_figure_and_csv(
      folder / kTorqueDisplayPlot, engine::render_plot(torque_display_panels(r), 1200, 1400), folder / kTorqueDisplayCsv, header, r.runs.size(),
      [&](std::ostream& f, std::size_t i) {
        const TorqueDisplayRun& x = r.runs[i];
        f << x.gain << ',' << x.hand << ',' << x.torque_rms_Nm << ',' << x.hand_torque_rms_Nm << ','
          << x.limited_fraction << ',' << x.ball_off_centre_rms_m << ',' << x.falls << ',' << x.best_s << '\n';
      },
      out);
  // the first gain at which the limit cuts the scripted game's torque a tenth of the time
  double cut_from = NAN;
  for (const TorqueDisplayRun& x : r.runs)
    if (x.hand == "scripted" && x.limited_fraction > 0.1) {
      cut_from = x.gain;
      break;
    }
  nlohmann::json j;
  j["device"] = r.device;
  j["rate_Hz"] = r.rate_Hz;
  j["torque_limit_Nm"] = r.torque_limit_Nm;
  j["runs"] = r.runs.size();
  j["complete"] = !r.stopped_early;
  for (const char* hand : kHands) {
    const double g = first_fall(r, hand);
    j[std::string("first_fall_gain_") + hand] = std::isfinite(g) ? nlohmann::json(g) : nlohmann::json(nullptr);
  }
  j["limit_cuts_a_tenth_from_gain"] = std::isfinite(cut_from) ? nlohmann::json(cut_from) : nlohmann::json(nullptr);
  status = engine::write_summary(folder / kTorqueDisplaySummary, j.dump(2) + '\n', status, out);
  if (r.stopped_early)
    out << "stopped early by a signal: " << r.runs.size() << " of " << r.planned_runs
        << " runs measured; the files hold only those\n";
  out << std::setprecision(3);
  for (const char* hand : kHands) {
    double top = NAN;
    for (const TorqueDisplayRun& x : r.runs)
      if (x.hand == hand) top = std::isfinite(top) ? std::max(top, x.gain) : x.gain;
    out << "result, " << hand << " hand: ";
    const double g = first_fall(r, hand);
    if (!std::isfinite(top)) out << "no run of it was measured";
    else if (std::isfinite(g)) out << "the first ball fell at gain " << g;
    else out << "no ball fell at any gain up to " << top;
    out << '\n';
  }
  for (const TorqueDisplayRun& x : r.runs) {
    if (x.hand != "scripted" || x.gain != cut_from) continue;
    out << "from gain " << cut_from << " the device's " << r.torque_limit_Nm << " N m limit cuts the scripted game's "
        << "torque in " << std::lround(100.0 * x.limited_fraction) << " % of its ticks: past there a higher gain is "
        << "not felt, only clipped\n";
  }
  out << r.devices_left << '\n';
  return status;
}

}  // namespace falconry::app
