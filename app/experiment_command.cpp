#include "app/experiment_command.hpp"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <memory>
#include <ostream>
#include <thread>

#include "app/session.hpp"
#include "engine/plot.hpp"
#include "engine/recorder.hpp"
#include "engine/teleoperation.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/needle/needle.hpp"

namespace falconry::app {

namespace {

// the ball and beam's files in its folder
constexpr const char* kBallBeamCsv = "ball_beam.csv";
constexpr const char* kBallBeamPlot = "ball_beam_torques.png";

// the torques the hand gets: the wrist's joints 4-6, the stylus' torque
// about x, y, z, or a single Falcon's force at the grip along x and y (its
// lever turns the ball's torque into a force)
Image ball_beam_plot(const std::vector<engine::HapticSnapshot>& rows, bool wrist, bool lever) {
  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  std::vector<PlotPanel> panels;
  // the start's transient would set the scale of a run whose hand then holds
  // still: the axes fit what follows it, the start drawn clipped
  const bool long_run = !rows.empty() && rows.back().t_s > 3.0 * kStartTransient_s;
  const char* names[3] = {"q4", "q5", "q6"};
  const char* axes[3] = {"x", "y", "z"};
  for (int j = 0; j < (lever ? 2 : 3); ++j) {
    PlotPanel p{wrist   ? std::string("torque of joint ") + names[j]
                : lever ? std::string("force at the grip along ") + axes[j] + " (the lever's torque)"
                        : std::string("device torque about ") + axes[j],
                "time [s]", lever ? "[mN]" : "[mN m]", {}};
    p.series.push_back(PlotSeries{"displayed", {}, {}, kPalette[0]});
    p.series.push_back(PlotSeries{"operator's hand", {}, {}, kPalette[1]});
    if (long_run) p.fit_from_x = kStartTransient_s;
    p.min_y_span = kFigureMinSpan_mN;
    panels.push_back(p);
  }
  PlotPanel ball{"ball on the plate", "time [s]", "[mm]", {}};
  ball.min_y_span = kFigureMinSpan_mm;  // a micrometre's drift is no roll
  ball.series.push_back(PlotSeries{"x", {}, {}, kPalette[0]});
  ball.series.push_back(PlotSeries{"y", {}, {}, kPalette[2]});
  for (const engine::HapticSnapshot& s : rows) {
    for (std::size_t j = 0; j < panels.size(); ++j) {
      const int k = static_cast<int>(j);
      const double shown = wrist ? s.joint_torque_Nm[3 + j] : lever ? s.force_N[k] : s.torque_Nm[k];
      const double hand = wrist ? s.operator_joint_torque_Nm[k] : lever ? s.operator_force_N[k] : s.operator_torque_Nm[k];
      panels[j].series[0].x.push_back(s.t_s);
      panels[j].series[0].y.push_back(1e3 * shown);
      panels[j].series[1].x.push_back(s.t_s);
      panels[j].series[1].y.push_back(1e3 * hand);
    }
    const auto on = engine::read_view_member(s, &scenes::BallBeamView::ball_on_plate_m);
    ball.series[0].x.push_back(s.t_s);
    ball.series[0].y.push_back(1e3 * on[0]);
    ball.series[1].x.push_back(s.t_s);
    ball.series[1].y.push_back(1e3 * on[1]);
  }
  panels.push_back(ball);
  return engine::render_plot(panels, 1200, 1400);
}

Status write_ball_beam_results(const std::filesystem::path& folder, const std::vector<engine::HapticSnapshot>& rows,
                               bool wrist, bool lever, std::ostream& out) {
  const char* header =
      "t_s,ball_x_m,ball_y_m,ball_z_m,ball_on_plate_x_m,ball_on_plate_y_m,virtual_tau_x_Nm,virtual_tau_y_Nm,"
      "virtual_tau_z_Nm,device_tau_x_Nm,device_tau_y_Nm,device_tau_z_Nm,tau4_Nm,tau5_Nm,tau6_Nm,hand_tau_x_Nm,"
      "hand_tau_y_Nm,hand_tau_z_Nm,hand_tau4_Nm,hand_tau5_Nm,hand_tau6_Nm,device_fx_N,device_fy_N,hand_fx_N,"
      "hand_fy_N,balance_s,falls\n";
  const Status status = engine::write_figure_and_csv(
      folder / kBallBeamPlot, ball_beam_plot(rows, wrist, lever), folder / kBallBeamCsv, header, rows.size(),
      [&](std::ostream& f, std::size_t i) {
    const engine::HapticSnapshot& s = rows[i];
    const scenes::BallBeamView v = engine::read_view<scenes::BallBeamView>(s);
    f << s.t_s << ',' << v.ball_m[0] << ',' << v.ball_m[1] << ',' << v.ball_m[2] << ',' << v.ball_on_plate_m[0] << ','
      << v.ball_on_plate_m[1] << ',' << v.tau_ball_Nm[0] << ',' << v.tau_ball_Nm[1] << ',' << v.tau_ball_Nm[2] << ','
      << s.torque_Nm.x() << ',' << s.torque_Nm.y() << ',' << s.torque_Nm.z() << ',';
    for (std::size_t j = 3; j < 6; ++j) f << (wrist ? s.joint_torque_Nm[j] : 0.0) << ',';
    f << s.operator_torque_Nm.x() << ',' << s.operator_torque_Nm.y() << ',' << s.operator_torque_Nm.z() << ','
      << s.operator_joint_torque_Nm.x() << ',' << s.operator_joint_torque_Nm.y() << ','
      << s.operator_joint_torque_Nm.z() << ',' << s.force_N.x() << ',' << s.force_N.y() << ','
      << s.operator_force_N.x() << ',' << s.operator_force_N.y() << ',' << v.balance_s << ',' << v.falls << '\n';
      },
      out);
  const scenes::BallBeamView last = engine::read_view<scenes::BallBeamView>(rows.back());
  out << "result: " << last.falls << " falls; ";
  if (last.waiting) out << "a new ball waiting for a level plate";
  else out << "this round " << last.balance_s << " s";
  if (last.falls > 0) out << "; best finished round " << last.best_s << " s";
  out << '\n';
  return status;
}

}  // namespace

int run_experiment(const ExperimentOptions& o, std::ostream& out, std::ostream& err) {
  const bool needle = o.experiment == "needle";
  if (o.experiment != "ball-beam" && !needle) {
    err << "falconry: unknown experiment '" << o.experiment << "'; the experiments are: ball-beam needle\n";
    return 2;
  }
  const std::string device = !o.device.empty() ? o.device : needle ? "emulated-dual-falcon" : "emulated-falcon-wrist";
  DeviceChoice choice;
  if (Status s = parse_device(device, choice); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  if (o.operator_kind != "scripted" && o.operator_kind != "still" && o.operator_kind != "human") {
    err << "falconry: --operator must be scripted, still or human (got '" << o.operator_kind << "')\n";
    return 2;
  }
  const bool emulated_hand = o.operator_kind != "human";
  if (emulated_hand && !choice.emulated) {
    err << "falconry: a " << o.operator_kind << " operator can only hold an emulated device; use --operator human with '"
        << device << "'\n";
    return 2;
  }
  if (!emulated_hand && choice.emulated) {
    err << "falconry: nobody holds an emulated device in a headless experiment; use --operator scripted or still "
           "with '"
        << device << "', or --operator human with the real one (--device "
        << (device.rfind("emulated-", 0) == 0 ? device.substr(9) : std::string("falcon")) << ")\n";
    return 2;
  }
  double seconds = o.duration_s;
  if (needle) {
    if (!o.scheme.empty() && o.scheme != "uncoupled" && o.scheme != "coupled") {
      err << "falconry: --scheme must be uncoupled or coupled (got '" << o.scheme << "')\n";
      return 2;
    }
    if (o.plan.penetrations < 1 || o.plan.penetrations > 25) {
      err << "falconry: --penetrations must be 1 to 25 (got " << o.plan.penetrations << ")\n";
      return 2;
    }
    // the scripted plan sets the length; a human gets the same time
    seconds = needle_plan_seconds(o.plan) + 0.5;
  }
  // every tick is kept in memory for the plot
  if (const double most = max_kept_duration_s(o.config.rate_hz); !(seconds > 0.0 && seconds <= most)) {
    if (needle) {
      // the plan sets the length: say how many insertions fit
      scenes::NeedlePlan one = o.plan, none = o.plan;
      one.penetrations = 1;
      none.penetrations = 0;
      const double each = needle_plan_seconds(one) - needle_plan_seconds(none);
      const int fit = static_cast<int>((most - needle_plan_seconds(none) - 0.5) / each);
      err << "falconry: " << o.plan.penetrations << " insertions take " << seconds << " s; at " << o.config.rate_hz
          << " Hz an experiment keeps at most " << most << " s (every tick is kept): give --penetrations " << fit
          << " or fewer, or a lower --rate\n";
    } else {
      err << "falconry: --duration must be more than 0 and at most " << most << " s for an experiment at "
          << o.config.rate_hz << " Hz (every tick is kept)\n";
    }
    return 2;
  }
  if (Status s = make_run_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  // an output name taken by a folder or a device fails only after the run: say so before it
  if (Status s = check_output_names(o.config.out, needle ? std::vector<const char*>{kNeedleCsv, kNeedlePlot}
                                                          : std::vector<const char*>{kBallBeamCsv, kBallBeamPlot});
      !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  SessionOptions so;
  so.config = o.config;
  so.clock = emulated_hand ? "simulated" : "real";
  so.duration = from_seconds(seconds);
  so.keep_every = 1;
  so.write_csv = o.session_csv;  // the figures come from the rows kept in memory
  if (o.operator_kind == "still") {
    // the hand holds the pose it takes over at: the device's centre, level
    so.script = [](double) { return devices::HandPose(); };
  } else if (o.operator_kind == "scripted") {
    if (needle) {
      const scenes::NeedlePlan plan = o.plan;
      // the session opened the needle scene: it is a NeedleScene
      so.script_for = [plan](scenes::Scene& scene) {
        return scenes::needle_player(static_cast<scenes::NeedleScene&>(scene), plan);
      };
    } else {
      so.scripted = true;
    }
  }
  if (needle && !o.scheme.empty()) {
    // the scheme from the first tick (the scene starts in it, no blend); without
    // --scheme the configuration's (or the scene file's) stands
    const double scheme = o.scheme == "coupled" ? 1.0 : 0.0;
    so.adjust_settings = [scheme](scenes::SceneSettings& s) { s.set(*s.find("teleoperation.scheme"), scheme); };
  }
  Session session(so);
  std::string error;
  if (!session.open(o.experiment, device, error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  std::string scheme_name;
  if (needle) {
    // the scheme the scene runs, whoever set it
    const auto& params = session.scene()->params();
    for (std::size_t i = 0; i < params.size(); ++i)
      if (params[i].key == "teleoperation.scheme")
        scheme_name = params[i].choices[static_cast<std::size_t>(params[i].clamp(session.published_params()[i]))];
  }
  out << "experiment: " << session.scene()->title() << " on " << session.device_name() << ", " << o.operator_kind
      << " operator" << (needle ? ", " + scheme_name + " scheme" : std::string()) << ", " << seconds << " s of "
      << so.clock << " time\n"
      << std::flush;
  const int code = session.run_and_report(out, err);
  if (o.session_csv && code == 0)
    out << "wrote " << session.kept().size() << " rows to " << (o.config.out / "session.csv").string() << '\n';
  // the figures come from the rows kept in memory: a session.csv that could
  // not be written is reported above, and does not cost the results
  if (session.kept().empty()) return code ? code : 2;
  const Status s = needle ? write_needle_results(o.config.out, session.kept(), out)
                          : write_ball_beam_results(o.config.out, session.kept(),
                                                    choice.kind == DeviceKind::kFalconWrist,
                                                    choice.kind == DeviceKind::kFalcon, out);
  if (!s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  return code;
}

}  // namespace falconry::app
