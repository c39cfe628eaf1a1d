// `falconry demo torque-display`: seed 001's ball and beam with its torque
// display gain swept from 0 (the plate's torque is not shown at all) up to
// the parameter's top, 6, with the scripted player (who steers the ball round
// the plate and leans into the torque it feels) and with a still hand (which
// holds the plate level over a ball dropped at its centre). For each: the
// torque the hand gets, how often the device's torque limit cuts it, the
// ball's falls, and how far the ball wanders; where the hand can no longer
// hold the plate is the first gain at which a ball falls.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "core/status.hpp"
#include "engine/plot.hpp"

namespace falconry::app {

struct TorqueDisplayOptions {
  Config config;
  std::string device = "emulated-falcon-wrist";
  std::vector<double> gains{0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0};
  double seconds = 20.0;  // each run
};

struct TorqueDisplayRun {
  double gain = 0.0;
  std::string hand;  // scripted | still
  // after the first second
  double torque_rms_Nm = 0.0;       // displayed, |tau| (a single Falcon: the grip force's lever, in N m)
  double hand_torque_rms_Nm = 0.0;  // what the hand pushes back with
  double limited_fraction = 0.0;    // ticks cut at the force or torque limit
  double ball_off_centre_rms_m = 0.0;
  int falls = 0;
  double best_s = 0.0;  // the longest round (the last, unfinished, counted)
  bool done = false;
};

struct TorqueDisplayResult {
  std::string device;
  double rate_Hz = 0.0;
  double torque_limit_Nm = 0.0;
  std::vector<TorqueDisplayRun> runs;
  bool stopped_early = false;
  std::size_t planned_runs = 0;
  std::string devices_left;  // how the sessions left their devices (SweepTally::said)
};

// the files write_torque_display writes
std::vector<const char*> torque_display_outputs();
std::vector<engine::PlotPanel> torque_display_panels(const TorqueDisplayResult& result);
bool run_torque_display(const TorqueDisplayOptions& options, TorqueDisplayResult& result, std::ostream& out,
                        std::string& error);
Status write_torque_display(const std::filesystem::path& folder, const TorqueDisplayResult& result, std::ostream& out);

}  // namespace falconry::app
