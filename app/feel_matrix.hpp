// The closed-loop check of what a hand feels: a scene on an emulated device,
// held by one kind of hand, run on the simulated clock at the shipped gains,
// and judged on every signal the hand gets (force and torque): how often the
// device's limit clips it, how much of its power is a buzz above 30 Hz, the
// energy it puts into the hand, and the scene's own outcome (the ball's
// falls, the needle reaching the wax). The feel test asserts on it; the
// feel_matrix bench prints the table.
#pragma once

#include <string>
#include <vector>

#include "core/eigen_types.hpp"

namespace falconry::app {

// The hands (chosen):
//   still     holds the pose it takes over at, with the soft grip
//   scripted  the scene's own player (the ball steered round the plate, the
//             needle's insertions, the wall explored), with the soft grip
//   soft      a hand that explores the workspace with the soft grip (250 N/m
//             and 4 N s/m a Falcon grip, 1.5 N m/rad at the wrist): the
//             headless runs' walk (devices::exploring_pose), pushing along -x
//             once a lap to where its grip presses 4 N past the wall's plane
//   firm      the same exploration with the firm grip: 1000 N/m, 8 N s/m,
//             5 N m/rad (devices::firm_hand()), pressing the same 4 N
enum class FeelHand { kStill, kScripted, kSoft, kFirm };
const char* to_string(FeelHand hand);
const std::vector<FeelHand>& feel_hands();

// what the matrix runs: each scene, and the needle in both of seed 000's schemes
struct FeelCase {
  std::string scene;
  std::string scheme;  // the needle's: uncoupled (the shipped) or coupled; empty elsewhere
  std::string label() const { return scheme.empty() ? scene : scene + " " + scheme; }
};
const std::vector<FeelCase>& feel_cases();
const std::vector<std::string>& feel_devices();

struct FeelResult {
  std::string scene, device, hand;
  std::string error;  // the run did not happen
  int ticks = 0;
  double limited_fraction = 0.0;  // ticks with the force or torque clipped at the device's limit
  // after the first second: rms, and the part above 30 Hz (what a 33 ms
  // moving average leaves): its rms and its share of the power
  double force_rms_N = 0.0, force_buzz_N = 0.0, force_buzz_share = 0.0;
  double torque_rms_Nm = 0.0, torque_buzz_Nm = 0.0, torque_buzz_share = 0.0;
  // the energy the device put into the hand, the integral of F . v + tau . w
  double energy_J = 0.0, max_energy_J = 0.0;
  int falls = -1;                            // the ball and beam's
  bool ball_dropped = false;                 // and whether a ball ever dropped (the plate was level for 0.3 s)
  int insertions = -1, insertions_in_wax = -1;  // the needle's
  // the needle's: the tip's deepest, the largest force displayed in the
  // phantom and the depth it came at (the skin's puncture)
  double deepest_m = 0.0, peak_force_N = 0.0, peak_depth_m = 0.0;
  // the wall's: the mean force displayed at kWallProbe_m into it (within
  // 0.2 mm), -1 if the tool never was
  double wall_force_at_probe_N = -1.0;
};
inline constexpr double kWallProbe_m = 1e-3;

// rms, and rms and power share above about 30 Hz: what is left of each
// component after a centred moving average over 33 ms (a box's first null),
// for samples `dt_s` apart
struct Spectrum {
  double rms = 0.0, buzz = 0.0, share = 0.0;
};
Spectrum spectrum(const std::vector<Vec3>& x, double dt_s);

// `seconds` of simulated time (the needle: its scripted plan's length)
FeelResult run_feel(const FeelCase& c, const std::string& device, FeelHand hand, double seconds = 20.0,
                    double rate_hz = 1000.0);

// a buzz is felt when it is both a share of the signal and more than a hand
// notices (chosen: 10 % of the power, and 20 mN or 2 mN m rms, well under
// the fingertip's threshold of some 50 mN; the needle's F/T sensor noise,
// displayed in the uncoupled scheme, is 6 mN)
inline constexpr double kBuzzShare = 0.10, kBuzzFloor_N = 0.02, kBuzzFloor_Nm = 0.002;
bool buzzes(const FeelResult& r);

}  // namespace falconry::app
