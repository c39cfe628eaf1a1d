// `falconry kin`: kinematics on the command line, one JSON object per line in,
// one per line out, in the same order. A bad line gets {"error": "..."} and the
// run goes on.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "devices/composite/dual_falcon.hpp"
#include "devices/falcon/falcon_model.hpp"
#include "devices/composite/falcon_wrist.hpp"

namespace falconry::app {

// What `kin` computes with: the Falcon, the 5-DOF stylus geometry and the wrist.
struct KinModels {
  devices::FalconModel falcon;
  devices::DualFalconGeometry dual = devices::seed_dual_falcon_geometry();
  devices::WristParams wrist;
};

// a request is a few hundred bytes; a longer line gets an error answer
inline constexpr std::size_t kMaxKinLineBytes = 1 << 16;

// Answers one request line (without its newline).
std::string kin_answer(const KinModels& models, const std::string& line);

// Reads lines until end of input, until `out` fails (its reader went away) or
// until `stop` says so (a signal); returns the number of lines that got an error.
int run_kin(const KinModels& models, std::istream& in, std::ostream& out, bool (*stop)() = nullptr);

}  // namespace falconry::app
