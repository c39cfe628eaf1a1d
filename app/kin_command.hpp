// `falconry kin`: kinematics on the command line, one JSON object per line in,
// one per line out, in the same order. A bad line gets {"error": "..."} and the
// run goes on.
#pragma once

#include <iosfwd>
#include <string>

#include "devices/falcon_model.hpp"

namespace falconry::app {

// Answers one request line (without its newline).
std::string kin_answer(const devices::FalconModel& model, const std::string& line);

// Reads lines until end of input; returns the number of lines that got an error.
int run_kin(const devices::FalconModel& model, std::istream& in, std::ostream& out);

}  // namespace falconry::app
