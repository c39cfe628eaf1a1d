// `falconry demo coupling`: seed 000's needle teleoperation in its coupled
// scheme, one scripted insertion at each point of a grid of the coupling's
// stiffness K_c and damping B_c around Table 1's (170 N/m and 5 N s/m, with
// their rotational parts, 4 N m/rad and 1.2 N m s/rad, scaled alike), and for
// each: how well the hand feels the tissue (the displayed force against the
// tip sensor's), how closely the slave follows the master, and whether the
// loop stays stable. The map shows why Table 1's gains were chosen, and what
// doubling either does.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "core/status.hpp"
#include "engine/plot.hpp"

namespace falconry::app {

struct CouplingGrid {
  // factors on Table 1's coupling stiffness and damping (each's translational
  // and rotational part; the master's own translational damper, 5 N s/m,
  // follows the damping's factor; its rotational one stays 0)
  std::vector<double> stiffness_factor{0.25, 0.5, 1.0, 2.0, 4.0, 5.8};
  std::vector<double> damping_factor{0.25, 0.5, 1.0, 2.0, 4.0, 10.0};
};

struct CouplingOptions {
  Config config;
  std::string device = "emulated-dual-falcon";
  CouplingGrid grid{};
};

struct CouplingPoint {
  double stiffness_factor = 1.0, damping_factor = 1.0;
  double stiffness_N_m = 0.0, damping_N_s_m = 0.0;  // the translational gains run
  // while the tip is in the phantom: the displayed force resisting the
  // insertion against the sensor's, rms, and the sensor's own rms
  double force_error_rms_N = 0.0;
  double sensor_rms_N = 0.0;
  // the master's target (x_m) against the slave's tip, over the whole run after the start, rms and largest
  double position_error_rms_m = 0.0;
  double position_error_max_m = 0.0;
  // stability, from what the hand gets
  double force_buzz_N = 0.0, force_buzz_share = 0.0;  // above 30 Hz (feel_matrix.hpp's measure)
  double limited_fraction = 0.0;
  double generated_J = 0.0;  // the passivity observer: the largest fall of the port's dissipated energy
  bool slave_fault = false;
  bool reached_wax = false;
  bool stable = false;
  bool done = false;  // its insertion ran to its end (a signal may stop the sweep first)
  bool left_at_zero = false;  // the master's output at the run's end
};

// The stated criterion: stable when the hand feels no buzz (feel_matrix's
// buzzes(): over 10 % of the varying power above 30 Hz and over 20 mN), the
// force is never cut at the device's limit, and the slave never faulted.
bool coupling_stable(const CouplingPoint& p);

struct CouplingResult {
  std::string device;
  double rate_Hz = 0.0;
  double table1_stiffness_N_m = 0.0, table1_damping_N_s_m = 0.0;
  std::vector<CouplingPoint> points;
  // a signal ended the sweep: only the points it finished are in `points`
  bool stopped_early = false;
  std::size_t planned_points = 0;
  std::string devices_left;  // how the sessions left their devices (SweepTally::said)
};

// the picture's two maps (force error, position error), Table 1's point marked on each
std::vector<engine::PlotPanel> coupling_panels(const CouplingResult& result);

// the files write_coupling writes
std::vector<const char*> coupling_outputs();

bool run_coupling(const CouplingOptions& options, CouplingResult& result, std::ostream& out, std::string& error);
// coupling.csv, coupling.png and coupling_summary.json into `folder`, the summary on `out`
Status write_coupling(const std::filesystem::path& folder, const CouplingResult& result, std::ostream& out);

}  // namespace falconry::app
