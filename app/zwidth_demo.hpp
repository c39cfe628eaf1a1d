// `falconry demo zwidth`: the Z-width of a device (Colgate and Brown 1994),
// measured on the device the loop drives. The Z-width probe
// (scenes/wall/zwidth_probe.hpp) touches the wall at each stiffness K and
// damping B of a grid; each contact is judged stable or not; the map is drawn
// against Colgate and Schenkel's passivity bound, b > K T / 2 + |B|, for the
// device's own damping b.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "core/status.hpp"
#include "scenes/wall/zwidth_probe.hpp"

namespace falconry::app {

struct ZWidthGrid {
  std::vector<double> stiffness_N_m;  // ascending
  std::vector<double> damping_N_s_m;  // ascending
};
// K from 50 to 12 800 N/m in steps of sqrt(2) (17 values), B at 0, 0.25, 0.5, 1, 1.5, 2, 3, 4, 6 and 8 N s/m (chosen:
// the Falcon's rating, 3000 N/m at 1 kHz, lies inside; the top K is past every device's boundary at 500 Hz)
ZWidthGrid default_zwidth_grid();

// The stated criterion: a contact is stable when, over its judged part (its
// last 0.5 s, after 2 s to settle), the tool stays on the floor (it never
// leaves it), the wall's force is never cut at the force limit, and either rests (its height varies by less than
// kZWidthStillAmplitude_m peak to peak) or is still ringing down (by less
// than kZWidthDecay of what it varied by over the half second before). A
// limit cycle, a buzz or a bounce does neither. Chosen from the measured
// trials: a resting contact varies by a few encoder counts (under 0.1 mm); a
// ring that keeps 0.8 of its size each half second decays by e in 2.2 s, as
// near the boundary as a grid step.
inline constexpr double kZWidthStillAmplitude_m = 0.3e-3;
inline constexpr double kZWidthDecay = 0.8;
bool zwidth_stable(const scenes::ZWidthTrial& trial);
// The observer's verdict on the wall alone (its port, without the device's
// b): passive when what it dissipated never fell by more than this part of
// what the contact took in (the impact's energy; the encoders' quantisation
// alone moves the count by a few parts in a thousand of it).
inline constexpr double kZWidthGeneratedPart = 0.02;
bool zwidth_passive(const scenes::ZWidthTrial& trial);

struct ZWidthOptions {
  Config config;          // rate, limits, the output folder
  std::string device = "emulated";
  std::string hand = "none";  // none | soft | firm (emulated devices)
  ZWidthGrid grid = default_zwidth_grid();
};

struct ZWidthPointResult {
  scenes::ZWidthPoint point;
  scenes::ZWidthTrial trial;
  bool stable = false;
  bool passive = false;  // the observer saw no more than the tolerance generated
};

struct ZWidthResult {
  std::string device;
  std::string hand;
  double rate_Hz = 0.0;
  // b along the floor's normal where the tool rests (DeviceRig::mechanism_damping_N_s_m)
  double physical_damping_N_s_m = 0.0;
  double hand_damping_N_s_m = 0.0;  // the emulated hand's (0: none)
  // from the position a force is computed from to the force going out: a
  // Falcon answers a command with the counts it read when the command came,
  // so the loop computes from counts one period old (the emulator: its reply
  // latency, rounded up to whole periods)
  double loop_delay_s = 0.0;
  std::vector<ZWidthPointResult> points;
  // the largest K at B = 0 with it and every smaller K of the grid stable (0: none)
  double max_stable_K_at_B0_N_m = 0.0;
  double grid_step = 0.0;  // the ratio of neighbouring K: the boundary's resolution
  std::string loop_report;   // the session's report at its end
  // a signal ended the sweep: only the points it finished are in `points`
  bool stopped_early = false;
  std::size_t planned_points = 0;

  double period_s() const { return 1.0 / rate_Hz; }
  // Colgate and Schenkel's K at B = 0, 2 b / T, for the device's b (and the hand's, when it holds)
  double colgate_schenkel_K_N_m(bool with_hand) const;
  // the same bound with the loop's delay d: b > K (T / 2 + d) + |B|
  double delayed_bound_K_N_m(bool with_hand) const;
};

// The force limit the probe needs: to lift the tool against its weight and
// hold a stiff wall's contact (chosen: three times the heaviest emulated
// tool's weight, the stylus' 0.6 N).
inline constexpr double kZWidthMinForceLimit_N = 2.0;

// Runs the sweep (headless; simulated time on emulated devices); false and
// `error` on bad input or a device that does not come up. A signal ends it
// early: the points finished are kept (stopped_early), none when it came
// before the first (false, and `error` says so).
// the files write_zwidth writes
std::vector<const char*> zwidth_outputs();

bool run_zwidth(const ZWidthOptions& options, ZWidthResult& result, std::ostream& out, std::string& error);
// zwidth.csv, zwidth.png and zwidth_summary.json into `folder`, and the summary on `out`
Status write_zwidth(const std::filesystem::path& folder, const ZWidthResult& result, std::ostream& out);

// A map the demo wrote, read back: the panel's Tune section draws the wall's
// gains in effect on it.
struct ZWidthMap {
  struct Point {
    double K_N_m = 0.0, B_N_s_m = 0.0;
    bool stable = false, passive = false;
  };
  std::filesystem::path csv;  // where it was read
  std::string device, hand;
  double rate_Hz = 0.0;
  double physical_damping_N_s_m = 0.0, hand_damping_N_s_m = 0.0;
  double max_stable_K_at_B0_N_m = 0.0;  // NaN: the sweep stopped before it was found
  bool complete = true;
  std::vector<Point> points;
  // the b of Colgate and Schenkel's line: the device's, and the hand's when one held it
  double bound_damping_N_s_m() const { return physical_damping_N_s_m + hand_damping_N_s_m; }
  // The measured point nearest (K, B): the grid's K nearest in ratio and its B
  // nearest in difference. Null when the map has no points, or (K, B) lies
  // beyond its last K or B by more than a grid step (the map says nothing there).
  const Point* nearest(double K_N_m, double B_N_s_m) const;
};
// Reads <folder>/zwidth.csv and <folder>/zwidth_summary.json. False with
// `error` empty when the folder holds no map; false with `error` saying which
// file and line is wrong when they are broken.
bool read_zwidth_map(const std::filesystem::path& folder, ZWidthMap& map, std::string& error);

}  // namespace falconry::app
