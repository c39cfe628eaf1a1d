#include "app/zwidth_demo.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/session.hpp"
#include "devices/emulation/falcon_emulator.hpp"
#include "engine/plot.hpp"
#include "engine/recorder.hpp"
#include "engine/safety.hpp"

namespace falconry::app {

namespace {
constexpr const char* kZWidthCsv = "zwidth.csv";
constexpr const char* kZWidthPlot = "zwidth.png";
constexpr const char* kZWidthSummary = "zwidth_summary.json";
// zwidth.csv's columns; the map reads the first four back
constexpr std::array<const char*, 15> kColumns = {
    "K_N_m",         "B_N_s_m",       "stable",       "passive",           "touched",
    "amplitude_m",   "earlier_amplitude_m", "mean_penetration_m", "contact_losses", "judged_losses",
    "generated_J",   "taken_J",       "peak_force_N", "limited_ticks",     "judged_limited_ticks"};
enum Column : std::size_t { kColK, kColB, kColStable, kColPassive };
// the summary's keys the map reads back
constexpr const char* kKeyDevice = "device";
constexpr const char* kKeyRate = "rate_Hz";
constexpr const char* kKeyHand = "hand";
constexpr const char* kKeyDeviceDamping = "physical_damping_Ns_m";
constexpr const char* kKeyHandDamping = "hand_damping_Ns_m";
constexpr const char* kKeyBoundary = "max_stable_K_at_B0_N_m";
constexpr const char* kKeyComplete = "complete";
constexpr const char* kKeyPoints = "points";
// past any device's Z-width and any wall's gain: a value beyond is not a map's
constexpr double kMapMaxK_N_m = 1e6, kMapMaxB_N_s_m = 1e3;
// a grid of the demo's is 170 points; a file far past any grid is not one of its maps (and would slow the panel)
constexpr std::size_t kMaxPoints = 10000;

devices::HandFeel feel_for(const std::string& hand) {
  if (hand == "soft") return devices::soft_hand();
  if (hand == "firm") return devices::firm_hand();
  return devices::no_hand();
}
}  // namespace

std::vector<const char*> zwidth_outputs() { return {kZWidthCsv, kZWidthPlot, kZWidthSummary}; }

ZWidthGrid default_zwidth_grid() {
  ZWidthGrid g;
  for (int k = 0; k <= 16; ++k) g.stiffness_N_m.push_back(50.0 * std::pow(2.0, 0.5 * k));
  g.damping_N_s_m = {0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0};
  return g;
}

bool zwidth_stable(const scenes::ZWidthTrial& t) {
  return t.touched && t.judged_losses == 0 && t.judged_limited_ticks == 0 && t.mean_penetration_m > 0.0 &&
         (t.amplitude_m < kZWidthStillAmplitude_m || t.amplitude_m < kZWidthDecay * t.earlier_amplitude_m);
}

bool zwidth_passive(const scenes::ZWidthTrial& t) { return t.generated_J <= kZWidthGeneratedPart * t.taken_J; }

double ZWidthResult::colgate_schenkel_K_N_m(bool with_hand) const {
  return engine::passive_stiffness_N_m(physical_damping_N_s_m + (with_hand ? hand_damping_N_s_m : 0.0), 0.0, period_s());
}

double ZWidthResult::delayed_bound_K_N_m(bool with_hand) const {
  return engine::passive_stiffness_N_m(physical_damping_N_s_m + (with_hand ? hand_damping_N_s_m : 0.0), 0.0, period_s(),
                                       loop_delay_s);
}

bool run_zwidth(const ZWidthOptions& o, ZWidthResult& r, std::ostream& out, std::string& error) {
  DeviceChoice choice;
  if (Status s = parse_device(o.device, choice); !s) {
    error = s.message();
    return false;
  }
  if (o.hand != "none" && o.hand != "soft" && o.hand != "firm") {
    error = "--hand must be none, soft or firm (got '" + o.hand + "')";
    return false;
  }
  if (!choice.emulated && o.hand != "none") {
    error = "--hand " + o.hand + " is an emulated operator's; on '" + o.device +
            "' give --hand none and let go of the grip while the probe runs";
    return false;
  }
  if (o.config.limits.max_force_N < kZWidthMinForceLimit_N) {
    std::ostringstream e;
    e << "the Z-width probe lifts the tool against its weight and holds it on the wall: it needs a force limit of "
         "at least "
      << kZWidthMinForceLimit_N << " N ([safety] max_force_N is " << o.config.limits.max_force_N << ")";
    error = e.str();
    return false;
  }
  if (o.grid.stiffness_N_m.empty() || o.grid.damping_N_s_m.empty()) {
    error = "the grid has no points";
    return false;
  }
  std::vector<scenes::ZWidthPoint> points;
  for (double B : o.grid.damping_N_s_m)
    for (double K : o.grid.stiffness_N_m) points.push_back({K, B});
  const scenes::ZWidthSchedule schedule;
  const scenes::SceneKind kind = scenes::zwidth_kind(points, schedule);

  SessionOptions so;
  so.config = o.config;
  so.clock = choice.emulated ? "simulated" : "real";
  so.kind = &kind;
  so.scripted = choice.emulated;
  so.hand = feel_for(o.hand);
  so.duration = from_seconds(schedule.lead_s + double(points.size()) * schedule.trial_s() + schedule.lift_s);
  Session session(so);
  if (!session.open(scenes::ZWidthProbe::kName, o.device, error)) return false;
  out << "demo zwidth: " << points.size() << " contacts (" << o.grid.stiffness_N_m.size() << " stiffnesses x "
      << o.grid.damping_N_s_m.size() << " dampings) on " << session.device_name() << ", hand " << o.hand << ", "
      << o.config.rate_hz << " Hz, " << to_seconds(so.duration) << " s of " << so.clock << " time\n"
      << std::flush;
  std::ostringstream report, problems;
  const int code = session.run_and_report(report, problems);
  r.loop_report = report.str();
  const auto& probe = static_cast<const scenes::ZWidthProbe&>(*session.scene());
  const std::size_t done = probe.completed_trials();
  if (code != 0 || (interrupted() && done == 0)) {
    error = interrupted() ? "stopped by a signal before the first contact was measured; nothing written; " +
                                session.exit_line()
            : problems.str().empty() ? "the sweep did not run to its end"
                                     : Session::reason(problems.str());
    return false;
  }
  r.device = session.device_name();
  r.hand = o.hand;
  r.rate_Hz = o.config.rate_hz;
  const Vec3 rest(0, 0, schedule.floor_m);
  r.physical_damping_N_s_m = session.rig()->mechanism_damping_N_s_m(rest, Vec3::UnitZ());
  r.hand_damping_N_s_m = o.hand == "none" ? 0.0 : session.hand_damping().b_N_s_m;
  const double T = 1.0 / o.config.rate_hz;
  const double latency = choice.emulated ? to_seconds(devices::EmulatorOptions{}.reply_latency) : T;
  r.loop_delay_s = std::max(1.0, std::ceil(latency / T - 1e-9)) * T;
  r.grid_step = o.grid.stiffness_N_m.size() > 1 ? o.grid.stiffness_N_m[1] / o.grid.stiffness_N_m[0] : 0.0;
  r.points.clear();
  r.planned_points = points.size();
  r.stopped_early = done < points.size();
  for (std::size_t i = 0; i < done; ++i) {
    ZWidthPointResult p;
    p.point = points[i];
    p.trial = probe.trials()[i];
    p.stable = zwidth_stable(p.trial);
    p.passive = zwidth_passive(p.trial);
    r.points.push_back(p);
  }
  // the boundary is known once an unstable K is found, or the whole column ran
  // (the B = 0 column's points come first)
  r.max_stable_K_at_B0_N_m = 0.0;
  bool found = !r.stopped_early || r.points.size() >= o.grid.stiffness_N_m.size();
  if (o.grid.damping_N_s_m.front() == 0.0) {
    for (const ZWidthPointResult& p : r.points) {
      if (p.point.damping_N_s_m != 0.0) continue;
      if (!p.stable) {
        found = true;
        break;
      }
      r.max_stable_K_at_B0_N_m = p.point.stiffness_N_m;
    }
  }
  if (!found) r.max_stable_K_at_B0_N_m = std::numeric_limits<double>::quiet_NaN();
  return true;
}

namespace {

Image zwidth_plot(const ZWidthResult& r) {
  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  using Mark = PlotSeries::Mark;
  char title[240];
  std::snprintf(title, sizeof title, "Z-width of '%s' at %g Hz, %s: the wall's stiffness K against its damping B%s",
                r.device.c_str(), r.rate_Hz, r.hand == "none" ? "no hand" : (r.hand + " hand").c_str(),
                r.stopped_early ? " (stopped early: part of the grid)" : "");
  PlotPanel p{title, "virtual damping B [N s/m]", "K [N/m]", {}};
  p.log_y = true;
  p.note = "stable: over each contact's last 0.5 s it rests or rings down, on the floor, under the limit\n"
           "ring: the wall's port alone (the device's b left out) generated > 2 % of the contact's energy";
  // the boundary at B = 0 said in numbers (labels on the grid would hide its points)
  if (std::isfinite(r.max_stable_K_at_B0_N_m) && r.max_stable_K_at_B0_N_m > 0.0) {
    char line[160];
    const bool hand = r.hand_damping_N_s_m > 0.0;
    std::snprintf(line, sizeof line, "\nat B = 0: stable up to %.0f N/m; 2b/T = %.0f N/m, b/(T/2 + d) = %.0f (b = %.2f%s)",
                  r.max_stable_K_at_B0_N_m, r.colgate_schenkel_K_N_m(hand), r.delayed_bound_K_N_m(hand),
                  r.physical_damping_N_s_m + r.hand_damping_N_s_m, hand ? ", with the hand's" : "");
    p.note += line;
  }
  PlotSeries stable{"stable", {}, {}, kPalette[2]};
  stable.mark = Mark::kDot;
  PlotSeries unstable{"unstable", {}, {}, kPalette[1]};
  unstable.mark = Mark::kCross;
  PlotSeries active{"wall generated energy", {}, {}, {40, 40, 40}};
  active.mark = Mark::kRing;
  active.size = 16.0;
  for (const ZWidthPointResult& q : r.points) {
    PlotSeries& s = q.stable ? stable : unstable;
    s.x.push_back(q.point.damping_N_s_m);
    s.y.push_back(q.point.stiffness_N_m);
    if (!q.passive) {
      active.x.push_back(q.point.damping_N_s_m);
      active.y.push_back(q.point.stiffness_N_m);
    }
  }
  // Colgate and Schenkel: K = 2 (b - B) / T, for B < b (the device's b, and with the hand's)
  // (drawn over the grid's stiffnesses: on a log axis it falls to K = 0 at B = b)
  double k_lo = INFINITY, k_hi = 0.0;
  for (const ZWidthPointResult& q : r.points) k_lo = std::min(k_lo, q.point.stiffness_N_m), k_hi = std::max(k_hi, q.point.stiffness_N_m);
  auto bound = [&](double b, const std::string& label, Rgb colour, double delay_s = 0.0) {
    PlotSeries line{label, {}, {}, colour};
    line.width = delay_s > 0.0 ? 1.5 : 2.5;
    const double top = r.points.empty() ? 1.0 : r.points.back().point.damping_N_s_m;
    for (int i = 0; i <= 400; ++i) {
      const double B = std::min(b, top) * i / 400.0;
      const double K = engine::passive_stiffness_N_m(b, B, r.period_s(), delay_s);
      if (K < 0.7 * k_lo) break;
      if (K > 1.4 * k_hi) continue;
      line.x.push_back(B);
      line.y.push_back(K);
    }
    return line;
  };
  char label[96];
  std::snprintf(label, sizeof label, "passive: b > KT/2 + |B|, b = %.2f", r.physical_damping_N_s_m);
  p.series.push_back(bound(r.physical_damping_N_s_m, label, kPalette[0]));
  if (r.hand_damping_N_s_m > 0.0) {
    std::snprintf(label, sizeof label, "with the hand's, b = %.2f", r.physical_damping_N_s_m + r.hand_damping_N_s_m);
    p.series.push_back(bound(r.physical_damping_N_s_m + r.hand_damping_N_s_m, label, kPalette[5]));
  }
  // the same bound for the loop's delay, for the b the boundary is read against (the hand's when it holds)
  std::snprintf(label, sizeof label, "with the loop's %g ms delay d: b > K(T/2 + d) + |B|", 1e3 * r.loop_delay_s);
  p.series.push_back(bound(r.physical_damping_N_s_m + r.hand_damping_N_s_m, label, {110, 110, 110}, r.loop_delay_s));
  p.series.push_back(stable);
  p.series.push_back(unstable);
  p.series.push_back(active);
  const scenes::VirtualWallParams shipped;
  PlotSeries defaults{"wall defaults", {shipped.damping_N_s_m}, {shipped.stiffness_N_m}, kPalette[3]};
  defaults.mark = Mark::kDiamond;
  defaults.size = 22.0;
  p.series.push_back(defaults);
  return engine::render_plot({p}, 1200, 800);
}

}  // namespace

Status write_zwidth(const std::filesystem::path& folder, const ZWidthResult& r, std::ostream& out) {
  std::string header;
  for (const char* c : kColumns) header += std::string(header.empty() ? "" : ",") + c;
  header += '\n';
  Status status = engine::write_figure_and_csv(
      folder / kZWidthPlot, zwidth_plot(r), folder / kZWidthCsv, header.c_str(), r.points.size(),
      [&](std::ostream& f, std::size_t i) {
        const ZWidthPointResult& p = r.points[i];
        f << p.point.stiffness_N_m << ',' << p.point.damping_N_s_m << ',' << int(p.stable) << ',' << int(p.passive)
          << ',' << int(p.trial.touched) << ',' << p.trial.amplitude_m << ',' << p.trial.earlier_amplitude_m << ',' << p.trial.mean_penetration_m << ','
          << p.trial.contact_losses << ',' << p.trial.judged_losses << ',' << p.trial.generated_J << ',' << p.trial.taken_J << ','
          << p.trial.peak_force_N << ',' << p.trial.limited_ticks << ',' << p.trial.judged_limited_ticks << '\n';
      },
      out);
  const bool hand = r.hand_damping_N_s_m > 0.0;
  nlohmann::json j;
  j[kKeyDevice] = r.device;
  j[kKeyRate] = r.rate_Hz;
  j[kKeyHand] = r.hand;
  j[kKeyDeviceDamping] = r.physical_damping_N_s_m;
  j["physical_damping_source"] =
      "the emulator's joint friction (2e-3 N m s/rad a motor joint) reflected through each Falcon's Jacobian at the "
      "floor's centre, along its normal";
  j[kKeyHandDamping] = r.hand_damping_N_s_m;
  j["loop_delay_s"] = r.loop_delay_s;
  if (std::isfinite(r.max_stable_K_at_B0_N_m)) j[kKeyBoundary] = r.max_stable_K_at_B0_N_m;
  else j[kKeyBoundary] = nullptr;  // a signal ended the sweep before the boundary was found
  j["grid_step"] = r.grid_step;
  j["colgate_schenkel_K_at_B0_N_m"] = r.colgate_schenkel_K_N_m(false);
  if (hand) j["colgate_schenkel_K_at_B0_with_hand_N_m"] = r.colgate_schenkel_K_N_m(true);
  j["delayed_bound_K_at_B0_N_m"] = r.delayed_bound_K_N_m(hand);
  j["delayed_bound_note"] =
      hand ? "b > K (T/2 + d) + |B|: the bound with the loop's delay d (the position a force is computed from is d "
             "old); with a hand's damping in b, the measured boundary lies between this and 2b/T"
           : "b > K (T/2 + d) + |B|: the bound with the loop's delay d (the position a force is computed from is d "
             "old), a sufficient condition for the device's viscous damping alone; the emulated Falcon's dry friction "
             "holds it stable past it, and the measured boundary follows 2b/T";
  int stable = 0, passive = 0;
  for (const ZWidthPointResult& p : r.points) stable += p.stable, passive += p.passive;
  j[kKeyPoints] = r.points.size();
  j[kKeyComplete] = !r.stopped_early;
  if (r.stopped_early) j["planned_points"] = r.planned_points;
  j["stable_points"] = stable;
  j["passive_points"] = passive;
  j["criterion"] = "stable: over the contact's last 0.5 s the tool never leaves the floor, the force is never cut at the "
                   "limit, and its height varies by "
                   "under 0.3 mm peak to peak or by under 0.8 of what it varied by over the 0.5 s before; passive: "
                   "what the passivity observer counted the wall dissipating never fell by more than 2 % of what the "
                   "contact took in";
  status = engine::write_summary(folder / kZWidthSummary, j.dump(2) + '\n', status, out);
  if (r.stopped_early)
    out << "stopped early by a signal: " << r.points.size() << " of " << r.planned_points
        << " contacts measured; the files hold only those\n";
  out << std::fixed << std::setprecision(0) << "result: " << stable << " of " << r.points.size()
      << " contacts stable; at B = 0 ";
  if (std::isfinite(r.max_stable_K_at_B0_N_m)) out << "up to K = " << r.max_stable_K_at_B0_N_m << " N/m";
  else out << "the boundary was not reached before the signal";
  out << std::fixed << std::setprecision(0) << " (grid step x" << std::setprecision(3) << r.grid_step
      << std::setprecision(0) << "); Colgate and Schenkel's 2b/T = " << r.colgate_schenkel_K_N_m(hand) << " N/m for b = "
      << std::setprecision(2) << r.physical_damping_N_s_m + (hand ? r.hand_damping_N_s_m : 0.0) << " N s/m"
      << (hand ? " (the device's and the hand's)" : " (the device's own)") << '\n' << std::defaultfloat;
  return status;
}

const ZWidthMap::Point* ZWidthMap::nearest(double K, double B) const {
  if (points.empty() || !(K > 0.0) || !std::isfinite(B)) return nullptr;
  std::vector<double> ks, bs;
  for (const Point& p : points) ks.push_back(p.K_N_m), bs.push_back(p.B_N_s_m);
  for (std::vector<double>* v : {&ks, &bs}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const double k_step = ks.size() > 1 ? ks[ks.size() - 1] / ks[ks.size() - 2] : 2.0;
  const double b_step = bs.size() > 1 ? bs[bs.size() - 1] - bs[bs.size() - 2] : 1.0;
  if (K > ks.back() * k_step || K < ks.front() / k_step || B > bs.back() + b_step || B < bs.front() - b_step)
    return nullptr;
  auto closest = [](const std::vector<double>& v, auto distance) {
    return *std::min_element(v.begin(), v.end(), [&](double a, double b) { return distance(a) < distance(b); });
  };
  const double k = closest(ks, [&](double v) { return std::abs(std::log(v / K)); });
  const double b = closest(bs, [&](double v) { return std::abs(v - B); });
  for (const Point& p : points)
    if (p.K_N_m == k && p.B_N_s_m == b) return &p;
  return nullptr;  // the grid has a hole there (a sweep stopped early)
}

bool read_zwidth_map(const std::filesystem::path& folder, ZWidthMap& map, std::string& error) {
  error.clear();
  map = ZWidthMap{};
  map.csv = folder / kZWidthCsv;
  const std::filesystem::path summary_path = folder / kZWidthSummary;
  std::error_code ec;
  if (!std::filesystem::exists(map.csv, ec) && !std::filesystem::exists(summary_path, ec)) return false;
  auto fail = [&](const std::filesystem::path& file, const std::string& what) {
    error = file.string() + ": " + what + " (falconry demo zwidth --out " + folder.string() + " writes it again)";
    map.points.clear();
    return false;
  };
  std::ifstream summary(summary_path);
  if (!summary) return fail(summary_path, std::string("cannot be read: ") + std::strerror(errno));
  std::size_t points = 0;  // as the summary says (0: it does not)
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(summary);
  } catch (const nlohmann::json::exception& e) {
    return fail(summary_path, std::string("not a Z-width summary (not JSON, or a number out of range: ") + e.what() + ")");
  }
  // each key: there, of its type, and within what a device and a rate can be
  auto wrong = [&](const char* key, const char* what) {
    return fail(summary_path, std::string("not a Z-width summary: its key \"") + key + "\" " + what);
  };
  auto text = [&](const char* key, std::string& to) {
    if (!j.contains(key)) return false;
    if (!j[key].is_string()) return false;
    to = j[key].get<std::string>();
    return true;
  };
  auto number = [&](const char* key, double lo, double hi, double& to) {
    if (!j.contains(key) || !j[key].is_number()) return false;
    to = j[key].get<double>();
    return to >= lo && to <= hi;
  };
  if (!j.is_object()) return fail(summary_path, "not a Z-width summary: not a JSON object");
  if (!text(kKeyDevice, map.device)) return wrong(kKeyDevice, "is missing or not text");
  if (!text(kKeyHand, map.hand)) return wrong(kKeyHand, "is missing or not text");
  if (!number(kKeyRate, 1.0, 1e5, map.rate_Hz)) return wrong(kKeyRate, "is missing or not a number from 1 to 100000");
  if (!number(kKeyDeviceDamping, 0.0, kMapMaxB_N_s_m, map.physical_damping_N_s_m))
    return wrong(kKeyDeviceDamping, "is missing or not a number from 0 to 1000");
  if (j.contains(kKeyHandDamping) && !number(kKeyHandDamping, 0.0, kMapMaxB_N_s_m, map.hand_damping_N_s_m))
    return wrong(kKeyHandDamping, "is not a number from 0 to 1000");
  if (!j.contains(kKeyBoundary)) return wrong(kKeyBoundary, "is missing");
  if (j[kKeyBoundary].is_null()) map.max_stable_K_at_B0_N_m = std::numeric_limits<double>::quiet_NaN();
  else if (!number(kKeyBoundary, 0.0, kMapMaxK_N_m, map.max_stable_K_at_B0_N_m))
    return wrong(kKeyBoundary, "is not null or a number from 0 to 1e6");
  if (j.contains(kKeyComplete)) {
    if (!j[kKeyComplete].is_boolean()) return wrong(kKeyComplete, "is not true or false");
    map.complete = j[kKeyComplete].get<bool>();
  }
  if (j.contains(kKeyPoints)) {
    double n = 0.0;
    if (!number(kKeyPoints, 1.0, double(kMaxPoints), n) || n != std::floor(n))
      return wrong(kKeyPoints, ("is not a whole number from 1 to " + std::to_string(kMaxPoints)).c_str());
    points = static_cast<std::size_t>(n);
  }
  std::ifstream f(map.csv);
  if (!f) return fail(map.csv, std::string("cannot be read: ") + std::strerror(errno));
  std::string line;
  if (!std::getline(f, line)) return fail(map.csv, "it is empty");
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a byte-order mark an editor put there
  if (!line.empty() && line.back() == '\r') line.pop_back();  // a file saved with CRLF line ends
  // the columns by name, wherever they are
  std::vector<std::string> names;
  {
    std::stringstream h(line);
    for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  }
  std::array<std::size_t, 4> at{};
  for (std::size_t c = 0; c < at.size(); ++c) {
    const auto it = std::find(names.begin(), names.end(), kColumns[c]);
    if (it == names.end()) return fail(map.csv, std::string("line 1 has no column ") + kColumns[c]);
    at[c] = static_cast<std::size_t>(it - names.begin());
  }
  for (std::size_t n = 2; std::getline(f, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      v.push_back(end != cell.c_str() && *end == '\0' ? x : std::numeric_limits<double>::quiet_NaN());
    }
    if (v.size() != names.size() && !(line.back() == ',' && v.size() + 1 == names.size()))
      return fail(map.csv, "line " + std::to_string(n) + " has " + std::to_string(v.size()) + " cells of the header's " +
                               std::to_string(names.size()) + " (cut short?)");
    auto cell = [&](Column c) { return at[c] < v.size() ? v[at[c]] : std::numeric_limits<double>::quiet_NaN(); };
    ZWidthMap::Point p{cell(kColK), cell(kColB), cell(kColStable) == 1.0, cell(kColPassive) == 1.0};
    const bool flags = (cell(kColStable) == 0.0 || cell(kColStable) == 1.0) &&
                       (cell(kColPassive) == 0.0 || cell(kColPassive) == 1.0);
    if (!(p.K_N_m > 0.0 && p.K_N_m <= kMapMaxK_N_m) || !(p.B_N_s_m >= 0.0 && p.B_N_s_m <= kMapMaxB_N_s_m) || !flags) {
      std::ostringstream why;
      why << "line " << n << " is not 0 < K <= " << kMapMaxK_N_m << " N/m, 0 <= B <= " << kMapMaxB_N_s_m
          << " N s/m, stable and passive as 0 or 1";
      return fail(map.csv, why.str());
    }
    if (map.points.size() == kMaxPoints)
      return fail(map.csv, "it has over " + std::to_string(kMaxPoints) + " points; no sweep of the demo's is that long");
    map.points.push_back(p);
  }
  if (map.points.empty()) return fail(map.csv, "it has no points");
  if (points && points != map.points.size())
    return fail(map.csv, "it holds " + std::to_string(map.points.size()) + " of the " + std::to_string(points) +
                             " points its summary names (a write cut short?)");
  return true;
}

}  // namespace falconry::app
