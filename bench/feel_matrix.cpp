// The closed-loop check's table: every scene on every emulated device under
// every kind of hand (app/feel_matrix.hpp), 20 simulated seconds each at the
// shipped gains. Usage: feel_matrix [rate_Hz]
#include <cstdio>
#include <cstdlib>

#include "app/feel_matrix.hpp"

int main(int argc, char** argv) {
  using namespace falconry;
  const double rate = argc > 1 ? std::atof(argv[1]) : 1000.0;
  if (!(rate >= 500.0 && rate <= 4000.0)) {
    std::fprintf(stderr, "feel_matrix: the rate must be 500 to 4000 Hz (got '%s')\n", argv[1]);
    return 2;
  }
  std::printf("%.0f Hz; limited: ticks at the device's force or torque limit; buzz: rms above 30 Hz and its share of "
              "the power; energy: into the hand, at the end and at most\n",
              rate);
  std::printf("%-16s %-21s %-8s %7s %9s %16s %9s %17s %16s %s\n", "scene", "device", "hand", "limited", "F rms N",
              "F buzz N (share)", "tau rms", "tau buzz (share)", "energy J (max)", "outcome");
  int bad = 0;
  for (const app::FeelCase& c : app::feel_cases()) {
    for (const std::string& device : app::feel_devices()) {
      for (app::FeelHand hand : app::feel_hands()) {
        const app::FeelResult r = app::run_feel(c, device, hand, 20.0, rate);
        if (!r.error.empty()) {
          std::printf("%-16s %-21s %-8s error: %s\n", r.scene.c_str(), device.c_str(), r.hand.c_str(), r.error.c_str());
          ++bad;
          continue;
        }
        char outcome[64] = "";
        if (r.falls >= 0)
          std::snprintf(outcome, sizeof outcome, r.ball_dropped ? "%d falls" : "no ball dropped (never level)",
                        r.falls);
        if (r.insertions >= 0)
          std::snprintf(outcome, sizeof outcome, "%d insertions, %d into the wax", r.insertions, r.insertions_in_wax);
        std::printf("%-16s %-21s %-8s %6.2f%% %9.3f %8.4f (%4.1f%%) %9.4f %9.5f (%4.1f%%) %7.3f (%6.3f) %s%s\n",
                    r.scene.c_str(), device.c_str(), r.hand.c_str(), 100.0 * r.limited_fraction, r.force_rms_N, r.force_buzz_N,
                    100.0 * r.force_buzz_share, r.torque_rms_Nm, r.torque_buzz_Nm, 100.0 * r.torque_buzz_share,
                    r.energy_J, r.max_energy_J, outcome, app::buzzes(r) ? "  BUZZ" : "");
        std::fflush(stdout);
      }
    }
  }
  return bad ? 1 : 0;
}
