// `falconry demo NAME`: the gain-tuning demos, headless, each one command that
// writes a CSV, a picture and a summary into --out. `falconry demo --list`
// names them, with a line on what each shows.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "app/config.hpp"

namespace falconry::app {

struct DemoInfo {
  std::string name;
  std::string shows;
};
const std::vector<DemoInfo>& demo_list();
std::vector<std::string> demo_names();

struct DemoOptions {
  Config config;
  std::string name;
  std::string device;  // empty: the demo's own
  std::string hand = "none";
  bool hand_given = false;  // --hand was on the command line
};

// 0 when it ran, 2 on bad input or a run that failed (what on `err`)
int run_demo(const DemoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace falconry::app
