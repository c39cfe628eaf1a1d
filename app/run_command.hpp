// The main job for one Falcon, real or emulated: load firmware, home, then
// render a virtual wall at the haptic rate for a while, print how the loop did
// and write a CSV of positions and forces.
#pragma once

#include <iosfwd>
#include <string>

#include "app/config.hpp"

namespace falconry::app {

struct RunOptions {
  Config config;
  std::string device = "auto";  // auto | emulated | falcon
  std::string clock = "real";   // real | simulated (emulated device only)
  int spin_us = 0;              // real clock: busy-wait this long before each deadline
};

// Returns the process exit code: 0 done, 2 bad input or a device problem the user must fix.
int run_falcon(const RunOptions& options, std::ostream& out, std::ostream& err);

// `falconry devices`: lists connected Falcons or says why they cannot be opened.
int run_devices(std::ostream& out, std::ostream& err);

}  // namespace falconry::app
