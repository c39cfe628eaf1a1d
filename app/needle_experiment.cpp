#include "app/needle_experiment.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <memory>
#include <ostream>

#include "engine/plot.hpp"
#include "engine/recorder.hpp"
#include "scenes/needle/needle.hpp"

namespace falconry::app {

namespace {

using scenes::NeedleView;

double depth_of(const engine::HapticSnapshot& s) { return engine::read_view_member(s, &NeedleView::depth_m); }

struct Penetration {
  std::size_t begin = 0, end = 0;  // rows with the tip in the phantom
};

// spans of rows with the tip below the skin; a span ends when the tip has
// been out for 50 ms (a needle that grazes the surface stays one insertion)
std::vector<Penetration> penetrations_of(const std::vector<engine::HapticSnapshot>& rows) {
  std::vector<Penetration> spans;
  std::size_t out = 50;  // rows since the tip was last inside
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (depth_of(rows[i]) <= 0.0) {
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

Vec3 needle_axis(const NeedleView& v) {
  const auto& b = v.tip;
  const Eigen::Quaterniond q(b.orientation_wxyz[0], b.orientation_wxyz[1], b.orientation_wxyz[2],
                             b.orientation_wxyz[3]);
  return q.normalized() * Vec3::UnitX();
}

}  // namespace

Resisting resisting(const engine::HapticSnapshot& s) {
  const NeedleView v = engine::read_view<NeedleView>(s);
  const Vec3 axis = needle_axis(v);
  return Resisting{-Eigen::Map<const Vec3>(v.sensor_force_N.data()).dot(axis), -s.force_N.dot(axis)};
}

Status write_needle_results(const std::filesystem::path& folder, const std::vector<engine::HapticSnapshot>& rows,
                            std::ostream& out) {
  const std::vector<Penetration> spans = penetrations_of(rows);
  std::vector<int> index(rows.size(), 0);
  std::vector<Resisting> axial(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) axial[i] = resisting(rows[i]);
  for (std::size_t p = 0; p < spans.size(); ++p)
    for (std::size_t i = spans[p].begin; i < spans[p].end; ++i) index[i] = static_cast<int>(p + 1);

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
    // the first drawn widest and underneath: insertions that follow the same
    // curve (the same tissue, the same gains) leave the ones before them seen
    const double width = std::max(2.0, 2.0 + 2.5 * static_cast<double>(spans.size() - 1 - p));
    PlotSeries a{label, {}, {}, colour, width}, b{label, {}, {}, colour, width};
    double peak = 0.0, peak_depth = 0.0, deepest = 0.0, peak_shown = 0.0;
    std::size_t peak_row = spans[p].begin, deepest_row = spans[p].begin;
    for (std::size_t i = spans[p].begin; i < spans[p].end; ++i) {
      const engine::HapticSnapshot& s = rows[i];
      a.x.push_back(1e3 * depth_of(s));
      a.y.push_back(axial[i].sensor_N);
      b.x.push_back(1e3 * depth_of(s));
      b.y.push_back(axial[i].shown_N);
      peak_shown = std::max(peak_shown, axial[i].shown_N);
      if (depth_of(s) > deepest) {
        deepest = depth_of(s);
        deepest_row = i;
      }
    }
    // the skin's peak: the largest force on the way in
    for (std::size_t i = spans[p].begin; i <= deepest_row; ++i) {
      if (axial[i].sensor_N > peak) {
        peak = axial[i].sensor_N;
        peak_depth = depth_of(rows[i]);
        peak_row = i;
      }
    }
    // after the puncture: the least force in the next 2 mm on the way in (none
    // when the peak is the deepest point: an old hole, no skin to give way)
    double after = peak;
    for (std::size_t i = peak_row; i <= deepest_row && depth_of(rows[i]) < peak_depth + 0.002; ++i)
      after = std::min(after, axial[i].sensor_N);
    // a puncture is a new hole; through an old one there is no skin to give
    // way, and no force after a puncture to give
    const bool punctured = engine::read_view<NeedleView>(rows[spans[p].end - 1]).holes >
                           engine::read_view<NeedleView>(rows[spans[p].begin]).holes;
    char after_text[24];
    if (punctured) std::snprintf(after_text, sizeof after_text, "%.3f", after);
    else std::snprintf(after_text, sizeof after_text, "none (old hole)");
    char line[240];
    // an insertion the run's end (a signal) cut short is said so: its figures are of a part of it
    const bool cut = spans[p].end == rows.size();
    std::snprintf(line, sizeof line, "%11zu  %21.3f  %15.2f  %18s  %12.1f  %18.3f%s\n", p + 1, peak, 1e3 * peak_depth,
                  after_text, 1e3 * deepest, peak_shown, cut ? "  (cut short: the run ended in the tissue)" : "");
    out << line;
    sensed.series.push_back(std::move(a));
    shown.series.push_back(std::move(b));
  }
  // the sensor's drawn wider underneath: uncoupled, the displayed force is the sensor's, on top of it
  PlotSeries depth{"depth [mm]", {}, {}, kPalette[0]}, force{"sensor, resisting [N]", {}, {}, kPalette[1], 5.0},
      display{"displayed, resisting [N]", {}, {}, kPalette[2]};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double t = rows[i].t_s;
    depth.x.push_back(t);
    depth.y.push_back(1e3 * depth_of(rows[i]));
    force.x.push_back(t);
    force.y.push_back(axial[i].sensor_N);
    display.x.push_back(t);
    display.y.push_back(axial[i].shown_N);
  }
  deep.series = {depth};
  timeline.series = {force, display};
  timeline.fit_from_x = kStartTransient_s;
  // every signal the hand gets: the torque too (a buzz in it once went unseen)
  PlotPanel torque{"displayed torque, master", "time [s]", "[mN m]", {}};
  torque.fit_from_x = kStartTransient_s;
  torque.min_y_span = kFigureMinSpan_mN;
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    PlotSeries tk{axes[k], {}, {}, kPalette[static_cast<std::size_t>(k)]};
    for (const engine::HapticSnapshot& s : rows) {
      tk.x.push_back(s.t_s);
      tk.y.push_back(1e3 * s.torque_Nm[k]);
    }
    torque.series.push_back(std::move(tk));
  }
  const char* header =
      "t_s,penetration,depth_m,dimple_m,layer,master_x_m,master_y_m,master_z_m,slave_x_m,slave_y_m,slave_z_m,"
      "command_x_m,command_y_m,command_z_m,sensor_fx_N,sensor_fy_N,sensor_fz_N,sensor_tx_Nm,sensor_ty_Nm,"
      "sensor_tz_Nm,sensor_axial_N,displayed_fx_N,displayed_fy_N,displayed_fz_N,displayed_tx_Nm,displayed_ty_Nm,"
      "displayed_tz_Nm,displayed_axial_N,hand_fx_N,hand_fy_N,hand_fz_N,scheme,slave_fault\n";
  return engine::write_figure_and_csv(
      folder / kNeedlePlot, engine::render_plot({sensed, shown, deep, timeline, torque}, 1200, 1900),
      folder / kNeedleCsv, header, rows.size(), [&](std::ostream& f, std::size_t i) {
    const engine::HapticSnapshot& s = rows[i];
    const NeedleView view = engine::read_view<NeedleView>(s);
    const Vec3 m = scenes::body_position(view.master_target), sl = scenes::body_position(view.tip),
               c = scenes::body_position(view.reference);
    f << s.t_s << ',' << index[i] << ',' << view.depth_m << ',' << view.dimple_m << ',' << view.layer;
    for (const Vec3& v : {m, sl, c}) f << ',' << v.x() << ',' << v.y() << ',' << v.z();
    for (double v : view.sensor_force_N) f << ',' << v;
    for (double v : view.sensor_torque_Nm) f << ',' << v;
    f << ',' << axial[i].sensor_N;
    f << ',' << s.force_N.x() << ',' << s.force_N.y() << ',' << s.force_N.z() << ',' << s.torque_Nm.x() << ','
      << s.torque_Nm.y() << ',' << s.torque_Nm.z() << ',' << axial[i].shown_N;
    f << ',' << s.operator_force_N.x() << ',' << s.operator_force_N.y() << ',' << s.operator_force_N.z() << ','
      << (view.scheme == static_cast<std::int32_t>(scenes::TeleoperationScheme::kCoupled) ? "coupled" : "uncoupled")
      << ',' << ((s.faults & engine::kFaultSlave) ? 1 : 0) << '\n';
      },
      out);
}

}  // namespace falconry::app
