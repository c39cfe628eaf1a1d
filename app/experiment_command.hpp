// `falconry experiment ball-beam`: the seed 001 experiment, headless. An
// operator (scripted: one who tries to keep the ball centred) plays the
// ball-and-beam game on a device for a while; the run's CSV and a plot of the
// wrist's joint torques against time (to set beside the seed's Figs. 8-10)
// are written.
// `falconry experiment needle`: seed 000's (see needle_experiment.hpp).
#pragma once

#include <iosfwd>
#include <string>

#include "app/config.hpp"
#include "app/needle_experiment.hpp"
#include "scenes/needle/needle_player.hpp"

namespace falconry::app {

struct ExperimentOptions {
  Config config;
  std::string experiment = "ball-beam";
  std::string device;  // empty: the experiment's own (ball-beam: emulated-falcon-wrist; needle: emulated-dual-falcon)
  std::string operator_kind = "scripted";  // scripted | still (emulated devices) | human (a real device)
  double duration_s = 20.0;                // ball-beam; the needle run's length follows from its plan
  bool session_csv = false;                // also every tick's every column to session.csv (10-20 MB)
  // needle
  // uncoupled (seed Fig. 6) | coupled (Fig. 7) | empty: as the configuration or the scene's file has it
  std::string scheme;
  scenes::NeedlePlan plan{};
};

int run_experiment(const ExperimentOptions& options, std::ostream& out, std::ostream& err);

}  // namespace falconry::app
