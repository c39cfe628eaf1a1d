#include "app/demo_command.hpp"

#include <algorithm>
#include <ostream>

#include "app/coupling_demo.hpp"
#include "app/device_rig.hpp"
#include "app/session.hpp"
#include "app/torque_display_demo.hpp"
#include "app/zwidth_demo.hpp"

namespace falconry::app {

const std::vector<DemoInfo>& demo_list() {
  static const std::vector<DemoInfo> list = {
      {"zwidth",
       "the stiffness and damping a device renders stably (its Z-width), touched at each point of a grid, against "
       "Colgate and Schenkel's passivity bound b > KT/2 + |B|"},
      {"torque-display",
       "the ball and beam's torque display gain from 0 to 6, with the scripted player and a still hand: the torque "
       "the hand gets, how often the device's limit cuts it, and whether the hand still holds the plate"},
      {"coupling",
       "seed 000's needle insertion at coupling gains around Table 1's: the force the hand misses, how far the slave "
       "trails, and where the loop buzzes"},
  };
  return list;
}

std::vector<std::string> demo_names() {
  std::vector<std::string> names;
  for (const DemoInfo& d : demo_list()) names.push_back(d.name);
  return names;
}

namespace {

// a demo's sweep, then its files: `run(options, result, out, error)`, then `write(folder, result, out)`
template <class Options, class Result, class Run, class Write>
int sweep_and_write(Options options, const DemoOptions& o, Run run, Write write, std::ostream& out, std::ostream& err) {
  options.config = o.config;
  if (!o.device.empty()) options.device = o.device;
  Result result;
  std::string error;
  if (!run(options, result, out, error)) {
    err << "falconry: " << error << '\n';
    return interrupted() ? 130 : 2;
  }
  if (Status s = write(o.config.out, result, out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  return 0;
}

}  // namespace

int run_demo(const DemoOptions& o, std::ostream& out, std::ostream& err) {
  const std::vector<std::string> names = demo_names();
  if (std::find(names.begin(), names.end(), o.name) == names.end()) {
    err << "falconry: unknown demo '" << o.name << "'; the demos are:";
    for (const std::string& n : names) err << ' ' << n;
    err << " (falconry demo --list says what each shows)\n";
    return 2;
  }
  if (o.name != "zwidth" && o.hand_given) {
    err << "falconry: --hand is the zwidth demo's; the " << o.name << " demo brings its own operator: drop it\n";
    return 2;
  }
  // bad input before the folder is made
  DeviceChoice choice;
  if (Status s = parse_device(o.device.empty() ? "emulated" : o.device, choice); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  if (Status s = make_run_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  // an output name taken by a folder or a device would fail only after the sweep: say so before it
  const std::vector<const char*> outputs = o.name == "coupling"         ? coupling_outputs()
                                           : o.name == "torque-display" ? torque_display_outputs()
                                                                        : zwidth_outputs();
  if (Status s = check_output_names(o.config.out, outputs); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  if (o.name == "coupling")
    return sweep_and_write<CouplingOptions, CouplingResult>({}, o, run_coupling, write_coupling, out, err);
  if (o.name == "torque-display")
    return sweep_and_write<TorqueDisplayOptions, TorqueDisplayResult>({}, o, run_torque_display, write_torque_display,
                                                                      out, err);
  ZWidthOptions z;
  z.hand = o.hand;
  return sweep_and_write<ZWidthOptions, ZWidthResult>(
      z, o, run_zwidth,
      [](const std::filesystem::path& folder, const ZWidthResult& r, std::ostream& said) {
        said << r.loop_report;
        return write_zwidth(folder, r, said);
      },
      out, err);
}

}  // namespace falconry::app
