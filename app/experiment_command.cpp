#include "app/experiment_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <ostream>
#include <thread>

#include "app/session.hpp"
#include "engine/plot.hpp"
#include "engine/teleoperation.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/needle/needle.hpp"

namespace falconry::app {

// A player who keeps the ball centred. Outer loop: a PD law on the ball's
// place on the plate gives the acceleration wanted, hence the tilt that gives
// it on a rolling ball (a = 5/7 g sin tilt). Inner loop: the displayed torque
// pushes the hand, so the hand's aim is corrected by the integral of the
// plate's tilt error, as a person leans into a load they feel. Gains chosen
// for about a second to settle; the inner loop slower (6 to 15 /s): at 30 /s
// it oscillated against the device's and the plate's lag.
devices::PoseTrajectory ball_beam_player(scenes::BallBeamScene& scene) {
  struct Aim {
    Vec3 correction = Vec3::Zero();  // rotation vector added to the wanted tilt
    double last_t = -1.0;
  };
  auto aim = std::make_shared<Aim>();
  return [&scene, aim](double t) {
    const Vec3 p = scene.ball_on_plate_m(), v = scene.ball_velocity_m_s();
    const double kp = 1.6, kd = 2.5, roll = 5.0 / 7.0 * 9.81;
    // the wrist's hand (1.5 N m/rad) gives more under the torque it feels than
    // the stylus' two grips (about 3.4 N m/rad): it leans in faster
    const double ki = scene.degrees_of_freedom() == 6 ? 15.0 : 6.0;
    const Vec3 a = -kp * p - kd * v;
    const double ty = std::clamp(a.x() / roll, -0.3, 0.3), tx = std::clamp(-a.y() / roll, -0.3, 0.3);
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(tx, Vec3::UnitX()) * Eigen::AngleAxisd(ty, Vec3::UnitY()));
    // each emulator calls this from its own substeps, a little out of step
    // with the other's: integrate over the newest time seen, not over calls
    const double dt = aim->last_t < 0.0 ? 0.0 : std::clamp(t - aim->last_t, 0.0, 0.01);
    aim->last_t = std::max(aim->last_t, t);
    const Vec3 error = rotation_log((tilt * scene.plate_orientation().conjugate()).normalized());
    aim->correction = (aim->correction + ki * dt * Vec3(error.x(), error.y(), 0.0)).cwiseMax(-0.4).cwiseMin(0.4);
    const Eigen::Quaterniond aimed = rotation_exp(aim->correction) * tilt;
    if (scene.degrees_of_freedom() < 5) return devices::HandPose(scene.grip_for_tilt(aimed), Eigen::Quaterniond::Identity());
    return devices::HandPose(Vec3::Zero(), scene.hand_for_tilt(aimed));
  };
}

devices::PoseTrajectory scripted_player(scenes::Scene& scene) {
  if (auto* game = dynamic_cast<scenes::BallBeamScene*>(&scene)) return ball_beam_player(*game);
  if (auto* needle = dynamic_cast<scenes::NeedleScene*>(&scene)) {
    NeedlePlan plan;
    plan.penetrations = 1000;  // as many as the run has time for
    return needle_player(*needle, plan);
  }
  return devices::scripted_pose;
}

namespace {

Status write_ball_beam_plot(const std::filesystem::path& path, const std::vector<engine::HapticSnapshot>& rows,
                            bool wrist) {
  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  std::vector<PlotPanel> panels;
  const char* names[3] = {"q4", "q5", "q6"};
  const char* axes[3] = {"x", "y", "z"};
  for (int j = 0; j < 3; ++j) {
    PlotPanel p{wrist ? std::string("torque of joint ") + names[j] : std::string("device torque about ") + axes[j],
                "time [s]", "[mN m]", {}};
    p.series.push_back(PlotSeries{"displayed", {}, {}, kPalette[0]});
    p.series.push_back(PlotSeries{"operator's hand", {}, {}, kPalette[1]});
    panels.push_back(p);
  }
  PlotPanel ball{"ball on the plate", "time [s]", "[mm]", {}};
  ball.series.push_back(PlotSeries{"x", {}, {}, kPalette[0]});
  ball.series.push_back(PlotSeries{"y", {}, {}, kPalette[2]});
  for (const engine::HapticSnapshot& s : rows) {
    for (std::size_t j = 0; j < 3; ++j) {
      const double shown = wrist ? s.joint_torque_Nm[3 + j] : s.torque_Nm[static_cast<int>(j)];
      panels[j].series[0].x.push_back(s.t_s);
      panels[j].series[0].y.push_back(1e3 * shown);
      panels[j].series[1].x.push_back(s.t_s);
      panels[j].series[1].y.push_back(1e3 * (wrist ? s.operator_joint_torque_Nm[static_cast<int>(j)] : s.operator_torque_Nm[static_cast<int>(j)]));
    }
    ball.series[0].x.push_back(s.t_s);
    ball.series[0].y.push_back(1e3 * s.figures[6]);
    ball.series[1].x.push_back(s.t_s);
    ball.series[1].y.push_back(1e3 * s.figures[7]);
  }
  panels.push_back(ball);
  return write_png(path, engine::render_plot(panels, 1200, 1400));
}

Status write_ball_beam_results(const std::filesystem::path& folder, const std::vector<engine::HapticSnapshot>& rows,
                               bool wrist, std::ostream& out) {
  const auto csv = folder / "ball_beam.csv";
  {
    std::ofstream f(csv);
    f << "t_s,ball_x_m,ball_y_m,ball_z_m,ball_on_plate_x_m,ball_on_plate_y_m,virtual_tau_x_Nm,virtual_tau_y_Nm,"
         "virtual_tau_z_Nm,device_tau_x_Nm,device_tau_y_Nm,device_tau_z_Nm,tau4_Nm,tau5_Nm,tau6_Nm,hand_tau_x_Nm,"
         "hand_tau_y_Nm,hand_tau_z_Nm,hand_tau4_Nm,hand_tau5_Nm,hand_tau6_Nm,balance_s,falls\n"
      << std::setprecision(9);
    for (const engine::HapticSnapshot& s : rows) {
      f << s.t_s << ',' << s.bodies[1].position[0] << ',' << s.bodies[1].position[1] << ',' << s.bodies[1].position[2]
        << ',' << s.figures[6] << ',' << s.figures[7] << ',' << s.figures[3] << ',' << s.figures[4] << ','
        << s.figures[5] << ',' << s.torque_Nm.x() << ',' << s.torque_Nm.y() << ',' << s.torque_Nm.z() << ',';
      for (std::size_t j = 3; j < 6; ++j) f << (wrist ? s.joint_torque_Nm[j] : 0.0) << ',';
      f << s.operator_torque_Nm.x() << ',' << s.operator_torque_Nm.y() << ',' << s.operator_torque_Nm.z() << ','
        << s.operator_joint_torque_Nm.x() << ',' << s.operator_joint_torque_Nm.y() << ','
        << s.operator_joint_torque_Nm.z() << ',' << s.scene_value << ',' << s.figures[0] << '\n';
    }
    if (!f) return Status::error("writing " + csv.string() + " failed (disk full?)");
  }
  const auto png = folder / "ball_beam_torques.png";
  if (Status s = write_ball_beam_plot(png, rows, wrist); !s) return s;
  const engine::HapticSnapshot& last = rows.back();
  out << "result: " << static_cast<int>(last.figures[0]) << " falls; this round " << last.scene_value
      << " s; best finished round " << last.figures[1] << " s\n";
  out << "wrote " << rows.size() << " rows to " << csv.string() << "\nwrote " << png.string() << '\n';
  return Status::ok();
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
  if (o.operator_kind != "scripted" && o.operator_kind != "human") {
    err << "falconry: --operator must be scripted or human (got '" << o.operator_kind << "')\n";
    return 2;
  }
  if (o.operator_kind == "scripted" && !choice.emulated) {
    err << "falconry: a scripted operator can only hold an emulated device; use --operator human with '" << device
        << "'\n";
    return 2;
  }
  double seconds = o.duration_s;
  if (needle) {
    if (o.scheme != "uncoupled" && o.scheme != "coupled") {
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
  // every tick is kept in memory for the plot: about 0.8 kB each
  if (!(seconds > 0.0 && seconds <= 300.0)) {
    err << "falconry: --duration must be more than 0 and at most 300 s for an experiment\n";
    return 2;
  }
  if (Status s = make_output_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  SessionOptions so;
  so.config = o.config;
  so.clock = o.operator_kind == "scripted" ? "simulated" : "real";
  so.duration = from_seconds(seconds);
  so.keep_every = 1;
  if (o.operator_kind == "scripted") {
    if (needle) {
      const NeedlePlan plan = o.plan;
      so.script_for = [plan](scenes::Scene& scene) {
        return needle_player(dynamic_cast<scenes::NeedleScene&>(scene), plan);
      };
    } else {
      so.script_for = scripted_player;
    }
  }
  if (needle) {
    // the scheme from the first tick (the scene starts in it, no blend)
    const auto scheme =
        o.scheme == "coupled" ? scenes::TeleoperationScheme::kCoupled : scenes::TeleoperationScheme::kUncoupled;
    so.adjust_settings = [scheme](scenes::SceneSettings& s) { s.needle.scheme = scheme; };
  }
  Session session(so);
  std::string error;
  if (!session.open(o.experiment, device, error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  out << "experiment: " << session.scene()->title() << " on " << session.device_name() << ", " << o.operator_kind
      << " operator" << (needle ? ", " + o.scheme + " scheme" : std::string()) << ", " << seconds << " s of "
      << so.clock << " time\n"
      << std::flush;
  if (!session.run_to_end(error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  out << "loop: " << session.summary().to_string() << '\n';
  const Status s = needle ? write_needle_results(o.config.out, session.kept(), out)
                          : write_ball_beam_results(o.config.out, session.kept(),
                                                    choice.kind == DeviceKind::kFalconWrist, out);
  if (!s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  return 0;
}

}  // namespace falconry::app
