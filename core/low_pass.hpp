// A first-order low-pass filter's gain per sample, y += a (x - y), for a
// cutoff in Hz sampled every dt (exact for an input held over the sample).
#pragma once

#include <cmath>
#include <numbers>

namespace falconry {

inline double low_pass_factor(double dt_s, double cutoff_hz) {
  return 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz * dt_s);
}

}  // namespace falconry
