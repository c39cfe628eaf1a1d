// `falconry experiment teleop-delay`: seed 000's needle insertion across a
// teleoperation link, once for each channel and each added delay, both ends
// in this process on the simulated clock (the link through
// engine/link_impairment.hpp, so every run is the same), or with --remote
// the slave in a process of its own over DDS. A scripted operator
// on an emulated master makes the same insertions each time. One row per
// (channel, delay) goes to teleop_delay.csv, and teleop_delay.png sets the
// channels side by side: the energy the link generated (stability), and the
// position and force errors (the price in transparency).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "engine/link_impairment.hpp"
#include "engine/snapshot.hpp"
#include "engine/teleop_channel.hpp"
#include "scenes/needle/needle_player.hpp"

namespace falconry::app {

inline constexpr const char* kTeleopDelayCsv = "teleop_delay.csv";
inline constexpr const char* kTeleopDelayPlot = "teleop_delay.png";

struct TeleopDelayOptions {
  Config config;
  std::string device = "emulated-dual-falcon";
  std::vector<double> delays_ms{0.0, 5.0, 20.0, 50.0, 100.0};
  std::vector<engine::ChannelKind> channels{engine::ChannelKind::kDirect, engine::ChannelKind::kTdpa,
                                            engine::ChannelKind::kWave};
  // coupled (default: the master feels the coupling spring through the round trip,
  // where the delay bites) | uncoupled (the sensor's force, through the slave's slow admittance)
  std::string scheme = "coupled";
  scenes::NeedlePlan plan{};
  engine::Impairment impairment{};  // on top of each delay (jitter, loss, reordering); its delay is the row's
  engine::ChannelSettings channel{};  // the wave impedance, the deadline
  // also every tick of each run to session_<channel>_<delay>ms.csv (each 10-20 MB)
  bool session_csv = false;
  // --remote: each run's slave in a process of its own, `program teleop
  // slave` over DDS on the loopback interface (domain `domain`, a namespace
  // of the run's own), the master here; both on the real clock, so a run
  // takes its plan's time. Each slave's output goes to
  // teleop_slave_<channel>_<delay>ms.log. The delay and the impairment are
  // added on each end's way out, on top of the real link's.
  bool remote = false;
  int domain = 0;
  std::filesystem::path program;      // the falconry executable the slaves run
  std::filesystem::path config_file;  // the configuration the master read, for the slaves too (empty: none)
};

// What one run across the link came to.
struct TeleopRun {
  double delay_ms = 0.0;
  engine::ChannelKind channel = engine::ChannelKind::kTdpa;
  bool stable = false;
  // the largest fall of the master port's count (passivity_observer.hpp):
  // the most energy the link handed the hand beyond what the hand put in
  double max_energy_generated_J = 0.0;
  double rms_position_error_m = 0.0;  // the needle's tip against the master's commanded tip (slave space)
  // the displayed force against what the slave returned that tick (in one
  // process), or against the newest the link brought (--remote: the two
  // ends share no clock, so the transport's delay is not in it)
  double rms_force_error_N = 0.0;
  double saturated_fraction = 0.0;    // ticks at the force limit or the motors' range
  double force_ripple_N = 0.0;        // the displayed force's rms above 20 Hz: a buzz
  double peak_force_N = 0.0;          // the largest displayed force
  double deepest_m = 0.0;             // the needle's deepest below the skin
  // the slave's packets lost, come too late (dropped) and from a second slave (ignored)
  std::uint64_t lost = 0, reordered = 0, foreign = 0, link_drops = 0;
  std::uint64_t received = 0;  // the slave's packets that came
  int slave_faults = 0;  // times the slave arm held (out of reach)
  bool remote = false;   // the slave in a process of its own
  // the real link was the one asked for: it never went down, and lost no
  // more than the impairment's share and a little (link_as_asked); a busy
  // machine stalls the link's threads, and its run measured that link
  bool link_as_asked = true;
};

// whether a --remote run's link lost no more than `asked` (the impairment's
// loss, a fraction) would, and never went down: 1 % of its packets and ten
// more, and three standard deviations of the asked loss (in its bursts), are allowed
bool link_as_asked(const TeleopRun& run, double asked, double burst);

// the figures of one run's rows (every tick kept; `remote`: the master's
// rows of a run whose slave ran in another process, its view at 50 Hz)
TeleopRun judge_teleop_run(const std::vector<engine::HapticSnapshot>& rows, double rate_hz, bool remote = false);

// a run is unstable past these (chosen): more than 50 mJ handed to the hand
// (a stable insertion's skin gives back under 5), or a ripple above 20 Hz
// over 0.3 N (an eighth of the skin's peak, and many times the sensor's noise)
inline constexpr double kUnstableEnergy_J = 0.05;
inline constexpr double kUnstableRipple_N = 0.3;

int run_teleop_delay(const TeleopDelayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace falconry::app
