#include "app/demo_command.hpp"

#include <ostream>

#include "app/device_rig.hpp"
#include "app/zwidth_demo.hpp"

namespace falconry::app {

const std::vector<DemoInfo>& demo_list() {
  static const std::vector<DemoInfo> list = {
      {"zwidth",
       "the stiffness and damping a device renders stably (its Z-width), touched at each point of a grid, against "
       "Colgate and Schenkel's passivity bound b > KT/2 + |B|"},
  };
  return list;
}

std::vector<std::string> demo_names() {
  std::vector<std::string> names;
  for (const DemoInfo& d : demo_list()) names.push_back(d.name);
  return names;
}

int run_demo(const DemoOptions& o, std::ostream& out, std::ostream& err) {
  if (o.name != "zwidth") {
    err << "falconry: unknown demo '" << o.name << "'; the demos are:";
    for (const std::string& n : demo_names()) err << ' ' << n;
    err << " (falconry demo --list says what each shows)\n";
    return 2;
  }
  ZWidthOptions z;
  z.config = o.config;
  if (!o.device.empty()) z.device = o.device;
  z.hand = o.hand;
  // bad input before the folder is made
  DeviceChoice choice;
  if (Status s = parse_device(z.device, choice); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  if (Status s = make_run_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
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

}  // namespace falconry::app
