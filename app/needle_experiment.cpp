#include "app/needle_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <memory>
#include <ostream>

#include "engine/plot.hpp"
#include "scenes/needle/needle.hpp"

namespace falconry::app {

namespace {

constexpr int kGridSide = 5;

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

double travel_m(const NeedlePlan& p) { return p.above_m + p.depth_m; }

double penetration_seconds(const NeedlePlan& p) {
  return p.move_s + travel_m(p) / p.insert_m_s + p.hold_s + travel_m(p) / p.withdraw_m_s;
}

// the commanded tip at `t` since the plan began
Vec3 plan_tip(const scenes::NeedleScene& scene, const NeedlePlan& p, double t) {
  const Vec3 up(0, 0, 1);
  Vec3 from = scene.needle_home_m();
  t -= p.settle_s;
  if (t < 0.0) return from;
  // straight to the insertion under way (a long run makes thousands)
  const int first = std::min(p.penetrations, static_cast<int>(t / penetration_seconds(p)));
  if (first > 0) {
    from = needle_site(scene, p, first - 1) + p.above_m * up;
    t -= first * penetration_seconds(p);
  }
  for (int i = first; i < p.penetrations; ++i) {
    const Vec3 site = needle_site(scene, p, i);
    const Vec3 start = site + p.above_m * up;
    if (t < p.move_s) return from + smoothstep(t / p.move_s) * (start - from);
    t -= p.move_s;
    const double down = travel_m(p) / p.insert_m_s;
    if (t < down) return start - p.insert_m_s * t * up;
    t -= down;
    if (t < p.hold_s) return site - p.depth_m * up;
    t -= p.hold_s;
    const double back = travel_m(p) / p.withdraw_m_s;
    if (t < back) return site - p.depth_m * up + p.withdraw_m_s * t * up;
    t -= back;
    from = start;
  }
  return from;
}

}  // namespace

double needle_plan_seconds(const NeedlePlan& p) {
  return 2.0 * p.settle_s + p.penetrations * penetration_seconds(p);
}

Vec3 needle_site(const scenes::NeedleScene& scene, const NeedlePlan& p, int i) {
  const scenes::TissueConfig& t = scene.config().tissue;
  Vec3 site(t.centre_m.x(), t.centre_m.y(), t.surface_z_m);
  if (p.same_site) return site;
  // rows of five along y, the rows along x, each centred on the phantom
  const int n = std::min(p.penetrations, kGridSide * kGridSide);
  const int k = i % (kGridSide * kGridSide);
  const int row = k / kGridSide, col = k % kGridSide;
  const int rows = (n + kGridSide - 1) / kGridSide;
  const int in_row = std::min(kGridSide, n - row * kGridSide);
  site.x() += (row - 0.5 * (rows - 1)) * p.spacing_m;
  site.y() += (col - 0.5 * (in_row - 1)) * p.spacing_m;
  return site;
}

devices::PoseTrajectory needle_player(scenes::NeedleScene& scene, const NeedlePlan& plan) {
  struct Start {
    double t0 = -1.0;
  };
  auto start = std::make_shared<Start>();
  return [&scene, plan, start](double t) {
    // still at the device's centre until the scene has taken its home
    if (!scene.homed()) return devices::HandPose();
    if (start->t0 < 0.0) start->t0 = t;
    const Vec3 tip = plan_tip(scene, plan, t - start->t0);
    return devices::HandPose(scene.hand_for_target(tip), scene.master_home_orientation());
  };
}

namespace {

struct Penetration {
  std::size_t begin = 0, end = 0;  // rows with the tip in the phantom
};

// spans of rows with the tip below the skin; a span ends when the tip has
// been out for 50 ms (a needle that grazes the surface stays one insertion)
std::vector<Penetration> penetrations_of(const std::vector<engine::HapticSnapshot>& rows) {
  std::vector<Penetration> spans;
  std::size_t out = 50;  // rows since the tip was last inside
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].scene_value <= 0.0) {
      ++out;
      continue;
    }
    // back in within 50 rows of leaving: the same insertion
    if (out >= 50) spans.push_back(Penetration{i, i + 1});
    spans.back().end = i + 1;
    out = 0;
  }
  return spans;
}

Vec3 needle_axis(const engine::HapticSnapshot& s) {
  const auto& b = s.bodies[0];
  const Eigen::Quaterniond q(b.orientation_wxyz[0], b.orientation_wxyz[1], b.orientation_wxyz[2],
                             b.orientation_wxyz[3]);
  return q.normalized() * Vec3::UnitX();
}

// the forces resisting the insertion (along the needle, toward its holder):
// the sensor's and the displayed
struct Resisting {
  double sensor_N = 0.0, shown_N = 0.0;
};

Resisting resisting(const engine::HapticSnapshot& s) {
  const Vec3 axis = needle_axis(s);
  return Resisting{-Vec3(s.figures[2], s.figures[3], s.figures[4]).dot(axis), -s.force_N.dot(axis)};
}

Vec3 body_position(const engine::SnapshotBody& b) { return Vec3(b.position[0], b.position[1], b.position[2]); }

}  // namespace

Status write_needle_results(const std::filesystem::path& folder, const std::vector<engine::HapticSnapshot>& rows,
                            std::ostream& out) {
  const std::vector<Penetration> spans = penetrations_of(rows);
  std::vector<int> index(rows.size(), 0);
  std::vector<Resisting> axial(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) axial[i] = resisting(rows[i]);
  for (std::size_t p = 0; p < spans.size(); ++p)
    for (std::size_t i = spans[p].begin; i < spans[p].end; ++i) index[i] = static_cast<int>(p + 1);

  const auto csv = folder / "needle.csv";
  {
    std::ofstream f(csv);
    f << "t_s,penetration,depth_m,dimple_m,layer,master_x_m,master_y_m,master_z_m,slave_x_m,slave_y_m,slave_z_m,"
         "command_x_m,command_y_m,command_z_m,sensor_fx_N,sensor_fy_N,sensor_fz_N,sensor_tx_Nm,sensor_ty_Nm,"
         "sensor_tz_Nm,sensor_axial_N,displayed_fx_N,displayed_fy_N,displayed_fz_N,displayed_tx_Nm,displayed_ty_Nm,"
         "displayed_tz_Nm,displayed_axial_N,hand_fx_N,hand_fy_N,hand_fz_N,scheme,slave_fault\n"
      << std::setprecision(9);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const engine::HapticSnapshot& s = rows[i];
      const Vec3 m = body_position(s.bodies[5]), sl = body_position(s.bodies[0]), c = body_position(s.bodies[6]);
      f << s.t_s << ',' << index[i] << ',' << s.scene_value << ',' << s.figures[0] << ',' << s.figures[1];
      for (const Vec3& v : {m, sl, c}) f << ',' << v.x() << ',' << v.y() << ',' << v.z();
      for (std::size_t k = 2; k < 8; ++k) f << ',' << s.figures[k];
      f << ',' << axial[i].sensor_N;
      f << ',' << s.force_N.x() << ',' << s.force_N.y() << ',' << s.force_N.z() << ',' << s.torque_Nm.x() << ','
        << s.torque_Nm.y() << ',' << s.torque_Nm.z() << ',' << axial[i].shown_N;
      f << ',' << s.operator_force_N.x() << ',' << s.operator_force_N.y() << ',' << s.operator_force_N.z() << ','
        << (s.params[0] >= 0.5 ? "coupled" : "uncoupled") << ',' << ((s.faults & engine::kFaultSlave) ? 1 : 0)
        << '\n';
    }
    if (!f) return Status::error("writing " + csv.string() + " failed (disk full?)");
  }

  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  PlotPanel sensed{"sensor force against depth (the needle's tip)", "depth [mm]", "[N]", {}};
  PlotPanel shown{"displayed force against depth (the master)", "depth [mm]", "[N]", {}};
  PlotPanel deep{"the tip's depth below the skin", "time [s]", "[mm]", {}};
  PlotPanel timeline{"force resisting the insertion", "time [s]", "[N]", {}};
  out << "penetration  peak sensor force [N] at depth [mm]  after puncture [N]  deepest [mm]  peak displayed [N]\n";
  for (std::size_t p = 0; p < spans.size(); ++p) {
    const Rgb colour = kPalette[p % kPalette.size()];
    const std::string label = "insertion " + std::to_string(p + 1);
    PlotSeries a{label, {}, {}, colour}, b{label, {}, {}, colour};
    double peak = 0.0, peak_depth = 0.0, deepest = 0.0, peak_shown = 0.0;
    std::size_t peak_row = spans[p].begin, deepest_row = spans[p].begin;
    for (std::size_t i = spans[p].begin; i < spans[p].end; ++i) {
      const engine::HapticSnapshot& s = rows[i];
      a.x.push_back(1e3 * s.scene_value);
      a.y.push_back(axial[i].sensor_N);
      b.x.push_back(1e3 * s.scene_value);
      b.y.push_back(axial[i].shown_N);
      peak_shown = std::max(peak_shown, axial[i].shown_N);
      if (s.scene_value > deepest) {
        deepest = s.scene_value;
        deepest_row = i;
      }
    }
    // the skin's peak: the largest force on the way in
    for (std::size_t i = spans[p].begin; i <= deepest_row; ++i) {
      if (axial[i].sensor_N > peak) {
        peak = axial[i].sensor_N;
        peak_depth = rows[i].scene_value;
        peak_row = i;
      }
    }
    // after the puncture: the least force in the next 2 mm on the way in (none
    // when the peak is the deepest point: an old hole, no skin to give way)
    double after = peak;
    for (std::size_t i = peak_row; i <= deepest_row && rows[i].scene_value < peak_depth + 0.002; ++i)
      after = std::min(after, axial[i].sensor_N);
    char line[160];
    std::snprintf(line, sizeof line, "%11zu  %21.3f  %15.2f  %18.3f  %12.1f  %18.3f\n", p + 1, peak, 1e3 * peak_depth,
                  after, 1e3 * deepest, peak_shown);
    out << line;
    sensed.series.push_back(std::move(a));
    shown.series.push_back(std::move(b));
  }
  PlotSeries depth{"depth [mm]", {}, {}, kPalette[0]}, force{"sensor, resisting [N]", {}, {}, kPalette[1]},
      display{"displayed, resisting [N]", {}, {}, kPalette[2]};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double t = rows[i].t_s;
    depth.x.push_back(t);
    depth.y.push_back(1e3 * rows[i].scene_value);
    force.x.push_back(t);
    force.y.push_back(axial[i].sensor_N);
    display.x.push_back(t);
    display.y.push_back(axial[i].shown_N);
  }
  deep.series = {depth};
  timeline.series = {force, display};
  const auto png = folder / "needle_force_depth.png";
  if (Status s = write_png(png, engine::render_plot({sensed, shown, deep, timeline}, 1200, 1600)); !s) return s;
  out << "wrote " << rows.size() << " rows to " << csv.string() << "\nwrote " << png.string() << '\n';
  return Status::ok();
}

}  // namespace falconry::app
