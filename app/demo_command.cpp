#include "app/demo_command.hpp"

#include <algorithm>
#include <ostream>

#include "app/coupling_demo.hpp"
#include "app/device_rig.hpp"
#include "app/zwidth_demo.hpp"

namespace falconry::app {

const std::vector<DemoInfo>& demo_list() {
  static const std::vector<DemoInfo> list = {
      {"zwidth",
       "the stiffness and damping a device renders stably (its Z-width), touched at each point of a grid, against "
       "Colgate and Schenkel's passivity bound b > KT/2 + |B|"},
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

int zwidth_demo(const DemoOptions& o, std::ostream& out, std::ostream& err) {
  ZWidthOptions z;
  z.config = o.config;
  if (!o.device.empty()) z.device = o.device;
  z.hand = o.hand;
  ZWidthResult result;
  std::string error;
  if (!run_zwidth(z, result, out, error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  out << result.loop_report;
  if (Status s = write_zwidth(o.config.out, result, out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  return 0;
}

int coupling_demo(const DemoOptions& o, std::ostream& out, std::ostream& err) {
  CouplingOptions c;
  c.config = o.config;
  if (!o.device.empty()) c.device = o.device;
  CouplingResult result;
  std::string error;
  if (!run_coupling(c, result, out, error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  if (Status s = write_coupling(o.config.out, result, out); !s) {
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
  if (o.name != "zwidth" && o.hand != "none") {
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
  if (o.name == "coupling") return coupling_demo(o, out, err);
  return zwidth_demo(o, out, err);
}

}  // namespace falconry::app
