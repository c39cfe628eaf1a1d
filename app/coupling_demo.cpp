#include "app/coupling_demo.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/demo_runs.hpp"
#include "app/feel_matrix.hpp"
#include "app/needle_experiment.hpp"
#include "app/session.hpp"
#include "engine/plot.hpp"
#include "engine/recorder.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/needle/needle_player.hpp"

namespace falconry::app {

namespace {
constexpr const char* kCouplingCsv = "coupling.csv";
constexpr const char* kCouplingPlot = "coupling.png";
constexpr const char* kCouplingSummary = "coupling_summary.json";

// one insertion (the scripted plan's first site, vertical), as experiment needle makes it
scenes::NeedlePlan one_insertion() {
  scenes::NeedlePlan plan;
  plan.penetrations = 1;
  return plan;
}

// the measures of one run's rows
void measure_insertion(const std::vector<engine::HapticSnapshot>& rows, double rate_hz, CouplingPoint& p) {
  std::vector<Vec3> forces;
  double err2 = 0.0, sensor2 = 0.0, pos2 = 0.0, highest = -INFINITY;
  std::size_t inside = 0, after = 0, limited = 0;
  for (const engine::HapticSnapshot& s : rows) {
    const scenes::NeedleView v = engine::read_view<scenes::NeedleView>(s);
    if (s.faults & engine::kFaultSlave) p.slave_fault = true;
    if (v.layer == 1) p.reached_wax = true;
    const double dissipated = engine::dissipated_energy_J(s);
    highest = std::max(highest, dissipated);
    p.generated_J = std::max(p.generated_J, highest - dissipated);
    if (s.t_s < kStartTransient_s) continue;
    ++after;
    if (s.faults & engine::kFaultLimited) ++limited;
    forces.push_back(s.force_N);
    const double e = (scenes::body_position(v.master_target) - scenes::body_position(v.tip)).norm();
    pos2 += e * e;
    p.position_error_max_m = std::max(p.position_error_max_m, e);
    if (v.depth_m > 0.0) {
      const Resisting r = resisting(s);
      err2 += (r.shown_N - r.sensor_N) * (r.shown_N - r.sensor_N);
      sensor2 += r.sensor_N * r.sensor_N;
      ++inside;
    }
  }
  if (inside) {
    p.force_error_rms_N = std::sqrt(err2 / double(inside));
    p.sensor_rms_N = std::sqrt(sensor2 / double(inside));
  }
  if (after) {
    p.position_error_rms_m = std::sqrt(pos2 / double(after));
    p.limited_fraction = double(limited) / double(after);
  }
  const Spectrum f = spectrum(forces, 1.0 / rate_hz);
  p.force_buzz_N = f.buzz;
  p.force_buzz_share = f.share;
}

}  // namespace

std::vector<const char*> coupling_outputs() { return {kCouplingCsv, kCouplingPlot, kCouplingSummary}; }

bool coupling_stable(const CouplingPoint& p) {
  const bool buzz = p.force_buzz_share > kBuzzShare && p.force_buzz_N > kBuzzFloor_N;
  return !buzz && p.limited_fraction == 0.0 && !p.slave_fault;
}

bool run_coupling(const CouplingOptions& o, CouplingResult& r, std::ostream& out, std::string& error) {
  DeviceChoice choice;
  if (Status s = parse_device(o.device, choice); !s) {
    error = s.message();
    return false;
  }
  if (!choice.emulated) {
    error = "the coupling demo's insertions are scripted, one for each of its " +
            std::to_string(o.grid.stiffness_factor.size() * o.grid.damping_factor.size()) +
            " points: it runs on an emulated master (--device emulated-dual-falcon, emulated-falcon-wrist or "
            "emulated); on '" + o.device + "', try the gains by hand in the window's needle scene";
    return false;
  }
  const auto positive = [](const std::vector<double>& v) {
    return !v.empty() && std::all_of(v.begin(), v.end(), [](double f) { return f > 0.0; });
  };
  if (!positive(o.grid.stiffness_factor) || !positive(o.grid.damping_factor)) {
    error = "the coupling grid's factors must be over 0, at least one of each";
    return false;
  }
  const scenes::NeedleConfig table1;
  r.device = device_name(choice);
  r.rate_Hz = o.config.rate_hz;
  r.table1_stiffness_N_m = table1.coupling.stiffness.force;
  r.table1_damping_N_s_m = table1.coupling.damping.force;
  const scenes::NeedlePlan plan = one_insertion();
  const double seconds = scenes::needle_plan_seconds(plan) + 0.5;
  out << "demo coupling: " << o.grid.stiffness_factor.size() * o.grid.damping_factor.size()
      << " scripted insertions (coupled scheme; seed 000's Table 1 K_c = " << r.table1_stiffness_N_m << " N/m times "
      << o.grid.stiffness_factor.front() << " to " << o.grid.stiffness_factor.back() << ", B_c = "
      << r.table1_damping_N_s_m << " N s/m times " << o.grid.damping_factor.front() << " to "
      << o.grid.damping_factor.back() << ") on " << r.device << " at " << r.rate_Hz << " Hz, " << seconds
      << " s of simulated time each\n"
      << std::flush;
  r.points.clear();
  for (double kf : o.grid.stiffness_factor) {
    for (double bf : o.grid.damping_factor) {
      CouplingPoint p;
      p.stiffness_factor = kf;
      p.damping_factor = bf;
      p.stiffness_N_m = kf * table1.coupling.stiffness.force;
      p.damping_N_s_m = bf * table1.coupling.damping.force;
      r.points.push_back(p);
    }
  }
  SweepTally tally;
  std::vector<std::string> errors(r.points.size());
  run_two_at_a_time(r.points.size(), [&](std::size_t i) {
    CouplingPoint& p = r.points[i];
    if (interrupted()) return;  // not begun: left out
    SessionOptions so = sweep_session(o.config, seconds);
    so.script_for = [plan](scenes::Scene& scene) {
      return scenes::needle_player(static_cast<scenes::NeedleScene&>(scene), plan);
    };
    const double kf = p.stiffness_factor, bf = p.damping_factor;
    so.adjust_settings = [&table1, kf, bf](scenes::SceneSettings& s) {
      auto set = [&](const char* key, double value) { s.set(*s.find(key), value); };
      set("teleoperation.scheme", 1.0);
      set("coupling.stiffness_N_m", kf * table1.coupling.stiffness.force);
      set("coupling.stiffness_Nm_rad", kf * table1.coupling.stiffness.moment);
      set("coupling.damping_N_s_m", bf * table1.coupling.damping.force);
      set("coupling.damping_Nm_s_rad", bf * table1.coupling.damping.moment);
      set("coupling.master_damping_N_s_m", bf * table1.coupling.displayed_damping.force);
    };
    Session session(so);
    std::ostringstream what;
    what << "the insertion at K_c x" << kf << ", B_c x" << bf;
    const auto* rows = run_sweep_point(session, scenes::NeedleScene::kName, o.device, what.str(), tally, errors[i]);
    if (!rows) return;
    measure_insertion(*rows, o.config.rate_hz, p);
    p.stable = coupling_stable(p);
    p.left_at_zero = session.rig()->device().output().force_N == Vec3::Zero() &&
                     session.rig()->device().output().torque_Nm == Vec3::Zero();
    p.done = true;
  });
  const bool ok = finish_sweep(r.points, errors, r.planned_points, r.stopped_early, "insertion", tally, error);
  r.devices_left = tally.said();
  return ok;
}

std::vector<engine::PlotPanel> coupling_panels(const CouplingResult& r) {
  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  using Mark = PlotSeries::Mark;
  auto map = [&](const char* title, const char* unit, double scale, double CouplingPoint::*value) {
    PlotPanel p{title, "coupling stiffness K_c [N/m]", "B_c [N s/m]", {}};
    p.log_x = p.log_y = true;
    for (const CouplingPoint& q : r.points) {
      if (std::find(p.x_ticks.begin(), p.x_ticks.end(), q.stiffness_N_m) == p.x_ticks.end()) p.x_ticks.push_back(q.stiffness_N_m);
      if (std::find(p.y_ticks.begin(), p.y_ticks.end(), q.damping_N_s_m) == p.y_ticks.end()) p.y_ticks.push_back(q.damping_N_s_m);
    }
    PlotSeries stable{"stable", {}, {}, kPalette[2]}, unstable{"buzzes, limited or faulted", {}, {}, kPalette[1]};
    stable.mark = Mark::kDot;
    unstable.mark = Mark::kCross;
    for (const CouplingPoint& q : r.points) {
      PlotSeries& s = q.stable ? stable : unstable;
      s.x.push_back(q.stiffness_N_m);
      s.y.push_back(q.damping_N_s_m);
      char text[32];
      std::snprintf(text, sizeof text, "%.*f %s", q.*value * scale < 10 ? 2 : 1, q.*value * scale, unit);
      p.labels.push_back({q.stiffness_N_m, q.damping_N_s_m, text});
    }
    p.series.push_back(stable);
    p.series.push_back(unstable);
    PlotSeries table1{"seed 000's Table 1", {r.table1_stiffness_N_m}, {r.table1_damping_N_s_m}, kPalette[3]};
    table1.mark = Mark::kDiamond;
    table1.size = 24.0;
    p.series.push_back(table1);
    return p;
  };
  char t1[200], t2[200];
  std::snprintf(t1, sizeof t1, "needle insertion, coupled scheme, %s at %g Hz: the force the hand misses%s",
                r.device.c_str(), r.rate_Hz, r.stopped_early ? " (stopped early)" : "");
  std::snprintf(t2, sizeof t2, "how far the slave's tip trails the master's target (rms over the insertion)");
  PlotPanel force = map(t1, "N", 1.0, &CouplingPoint::force_error_rms_N);
  force.note = "each point: the displayed force less the tip sensor's, resisting the insertion, rms while in tissue";
  PlotPanel trail = map(t2, "mm", 1e3, &CouplingPoint::position_error_rms_m);
  trail.note = "a cross: the hand feels a buzz (over 10 % of the force's power above 30 Hz), or a limit or fault";
  return {force, trail};
}

Status write_coupling(const std::filesystem::path& folder, const CouplingResult& r, std::ostream& out) {
  const char* header =
      "stiffness_factor,damping_factor,Kc_N_m,Bc_N_s_m,stable,force_error_rms_N,sensor_rms_N,position_error_rms_m,"
      "position_error_max_m,force_buzz_N,force_buzz_share,limited_fraction,generated_J,slave_fault,reached_wax\n";
  Status status = engine::write_figure_and_csv(
      folder / kCouplingPlot, engine::render_plot(coupling_panels(r), 1200, 1400), folder / kCouplingCsv, header, r.points.size(),
      [&](std::ostream& f, std::size_t i) {
        const CouplingPoint& p = r.points[i];
        f << p.stiffness_factor << ',' << p.damping_factor << ',' << p.stiffness_N_m << ',' << p.damping_N_s_m << ','
          << int(p.stable) << ',' << p.force_error_rms_N << ',' << p.sensor_rms_N << ',' << p.position_error_rms_m
          << ',' << p.position_error_max_m << ',' << p.force_buzz_N << ',' << p.force_buzz_share << ','
          << p.limited_fraction << ',' << p.generated_J << ',' << int(p.slave_fault) << ',' << int(p.reached_wax)
          << '\n';
      },
      out);
  const auto table1 = std::find_if(r.points.begin(), r.points.end(), [](const CouplingPoint& p) {
    return p.stiffness_factor == 1.0 && p.damping_factor == 1.0;
  });
  nlohmann::json j;
  j["device"] = r.device;
  j["rate_Hz"] = r.rate_Hz;
  j["table1_Kc_N_m"] = r.table1_stiffness_N_m;
  j["table1_Bc_N_s_m"] = r.table1_damping_N_s_m;
  j["points"] = r.points.size();
  j["complete"] = !r.stopped_early;
  if (r.stopped_early) j["planned_points"] = r.planned_points;
  j["stable_points"] = std::count_if(r.points.begin(), r.points.end(), [](const CouplingPoint& p) { return p.stable; });
  if (table1 != r.points.end()) {
    j["table1_force_error_rms_N"] = table1->force_error_rms_N;
    j["table1_position_error_rms_m"] = table1->position_error_rms_m;
    j["table1_stable"] = table1->stable;
  }
  j["criterion"] = "stable: no buzz the hand feels (over 10 % of the displayed force's varying power above 30 Hz and "
                   "over 20 mN rms), never cut at the force limit, and the slave never out of reach";
  status = engine::write_summary(folder / kCouplingSummary, j.dump(2) + '\n', status, out);
  if (r.stopped_early)
    out << "stopped early by a signal: " << r.points.size() << " of " << r.planned_points
        << " insertions measured; the files hold only those\n";
  const auto stable = std::count_if(r.points.begin(), r.points.end(), [](const CouplingPoint& p) { return p.stable; });
  const auto at_zero = std::count_if(r.points.begin(), r.points.end(), [](const CouplingPoint& p) { return p.left_at_zero; });
  out << std::setprecision(3) << "result: " << stable << " of " << r.points.size() << " insertions stable; "
      << (at_zero == static_cast<long>(r.points.size()) ? "every run ended with the master at zero force"
                                                          : "a run ended with the master NOT at zero force")
      << " (" << r.devices_left << ")"
      << "\nat Table 1's B_c (" << r.table1_damping_N_s_m << " N s/m):\n";
  for (const CouplingPoint& p : r.points) {
    if (p.damping_factor != 1.0) continue;
    out << "  K_c x" << p.stiffness_factor << " (" << p.stiffness_N_m << " N/m): force error " << p.force_error_rms_N
        << " N rms of " << p.sensor_rms_N << ", tip " << 1e3 * p.position_error_rms_m << " mm behind, "
        << (p.stable ? "stable" : "NOT stable") << '\n';
  }
  for (const CouplingPoint& p : r.points) {
    if (p.stable) continue;
    out << "NOT stable: K_c " << p.stiffness_N_m << " N/m, B_c " << p.damping_N_s_m << " N s/m ("
        << (p.slave_fault ? "the slave faulted"
            : p.limited_fraction > 0 ? "the force was cut at its limit"
                                     : "a buzz of " + std::to_string(static_cast<int>(std::lround(1e3 * p.force_buzz_N))) +
                                           " mN above 30 Hz")
        << ")\n";
  }
  return status;
}

}  // namespace falconry::app
