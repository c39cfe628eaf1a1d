// The guided wall demo, in the window's Tune section: a few short steps a
// class follows on the virtual wall (touch it; raise the stiffness until it
// buzzes; add damping until it stops; take the damping away and let the
// passivity controller hold it), judged by the passivity observer. Every try
// it sees (one setting of K, B and the controller while the tool touches the
// wall) is appended to a CSV with the student's name, so a class can compare.
// Pure logic: the panel feeds it a frame at a time and draws what it says.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "engine/snapshot.hpp"

namespace falconry::app {

enum class GuidedStep { kTouch, kStiffen, kDamp, kControl, kCompare };
inline constexpr int kGuidedSteps = 5;

// what the guide needs of one frame
struct GuidedFrame {
  double t_s = 0.0;           // the loop's time
  bool touching = false;      // the tool is inside the wall
  double dissipated_J = 0.0;  // engine::dissipated_energy_J: it falls only when the wall generates
  double K_N_m = 0.0, B_N_s_m = 0.0;
  bool controller = false;
  bool disturbed = false;  // engine::energy_disturbed: what the try saw is not the gains' doing
  std::uint32_t fault_count = 0;  // the loop's and the device's together, so far
  bool limited = false;  // the force cut at its limit (a buzz clipped there does not show)
};
// a frame from the wall scene's snapshot (the gains and the controller in effect on the haptic thread)
GuidedFrame guided_frame(const engine::HapticSnapshot& snapshot);

// a try that touched less than this is a brush of the wall, not kept
inline constexpr double kGuidedKeptTouch_s = 0.1;
// It buzzed when the wall kept generating: the observer's count fell in each
// of three half seconds of touching in a row, by more than kGuidedBuzz_J
// together. A single fast push makes its millijoules within one (the
// sampling's, on impact), and so does a fault's ramp-in at depth; a limit
// cycle makes them in every one. Measured on the emulated Falcon held 9 mm
// into the wall by the mouse's firm hand, at 1 kHz and B = 0: 0.08 mJ in
// 1.5 s at 6 kN/m (inside the firm hand's Z-width), 0.11 at 9 kN/m, 0.58 at
// 12 kN/m; in the window, where the mouse's aim follows the grip, 7 kN/m rang
// by 30 um making 0.3 mJ and 12 kN/m by 0.5 mm making 7.
inline constexpr double kGuidedBuzz_J = 0.2e-3;
inline constexpr double kGuidedBin_s = 0.5;
inline constexpr int kGuidedBuzzBins = 3;
// A try is judged (quiet or not) once it has touched long enough to show a buzz.
inline constexpr double kGuidedJudgedTouch_s = kGuidedBin_s * kGuidedBuzzBins;
// After a disturbance the tool is still thrown about by the ramp-in: the next
// try begins this long after the force is back in full (chosen).
inline constexpr double kGuidedSettle_s = 0.5;
// A try whose force was cut at its limit for more than this part of its
// touch is not judged: the limit flattens a buzz (the Z-width probe counts a
// contact at the limit as unstable for the same reason).
inline constexpr double kGuidedLimitedPart = 0.2;

struct GuidedTry {
  GuidedStep step = GuidedStep::kTouch;
  double start_s = 0.0, end_s = 0.0;
  double touched_s = 0.0;
  double K_N_m = 0.0, B_N_s_m = 0.0;
  bool controller = false;
  double generated_J = 0.0;  // the largest fall of the count below its high during the try
  double buzz_J = 0.0;       // the largest fall over kGuidedBuzzBins half seconds that each fell
  double buzz_touched_s = 0.0;  // its touched_s when it last buzzed
  double limited_s = 0.0;      // of its touch, at the force limit
  bool disturbed = false;    // a fault or a stall came during it: it does not count
  bool at_limit() const { return limited_s > kGuidedLimitedPart * touched_s; }
  bool buzzed() const;       // at some time during it (never one disturbed or at the limit)
  bool judged() const { return touched_s >= kGuidedJudgedTouch_s && !disturbed && !at_limit(); }
  // judged, and no buzz for its last kGuidedJudgedTouch_s * 2 (or none at all):
  // the passivity controller's damping, or a hand's, may quiet a buzz it began with
  bool quiet() const;
  // "buzzed", "buzzed then quiet", "quiet", "too short to judge", "disturbed" or "at the force limit"
  const char* verdict() const;
};

// gains the guide sets as a step begins (the user changes them after)
struct GuidedGains {
  double K_N_m = 0.0, B_N_s_m = 0.0;
  // and the observer to count from now (the controller then pays back only what is generated from here)
  bool restart_count = false;
};

// "1 try", "3 tries"
std::string tries_text(std::size_t n);

class GuidedWall {
 public:
  // `csv`: where the tries go (appended; a header when the file is new)
  GuidedWall(std::string who, std::filesystem::path csv);

  void observe(const GuidedFrame& frame);
  GuidedStep step() const { return step_; }
  int step_number() const { return static_cast<int>(step_) + 1; }
  const char* heading() const;
  // a sentence or two for the step, with what was found so far
  std::string text() const;
  // what the step asks for was seen
  bool step_done() const;
  void next();
  void back();
  // the gains the step just begun asks for, once
  std::optional<GuidedGains> take_request();

  // what was found: the K of the first try of the stiffen step that buzzed
  // at B = 0 (0: none yet), the least B > 0 of a quiet try of the damp step
  // at that K or above (-1: none yet), whether a quiet try of the control
  // step there had the controller on (and whether one was tried at all). A try under way counts as quiet only after
  // twice kGuidedJudgedTouch_s without a buzz.
  double buzz_K_N_m() const { return buzz_K_; }
  double quiet_B_N_s_m() const { return quiet_B_; }
  bool controller_held() const { return controller_held_; }
  bool controller_tried() const { return controller_tried_; }
  // tries a fault or a stall of the loop disturbed (kept, not judged)
  std::size_t disturbed_tries() const;

  const std::vector<GuidedTry>& tries() const { return tries_; }  // the closed ones
  const std::optional<GuidedTry>& current() const { return current_; }

  void set_who(const std::string& who) { who_ = who; }
  const std::string& who() const { return who_; }
  const std::filesystem::path& csv() const { return csv_; }
  // appends the closed tries not yet written; an error is kept (flush_error)
  // and the tries stay unwritten, for the next flush
  Status flush();
  // closes the try in progress, then flushes (the end of the demo or the window)
  Status finish();
  std::size_t written() const { return written_; }
  // the rows flush() would append, and the file's header: what a caller
  // shows when the file cannot be written, so nothing is lost
  std::string unwritten_rows() const;
  static std::string header();
  std::size_t unwritten() const { return tries_.size() - written_; }

 private:
  void close_try();
  void recount();  // what was found, from the tries
  void enter(GuidedStep step);

  std::string who_;
  std::filesystem::path csv_;
  std::string started_;  // when the demo began (UTC), a column of every row
  GuidedStep step_ = GuidedStep::kTouch;
  std::vector<GuidedTry> tries_;
  std::optional<GuidedTry> current_;
  double high_J_ = 0.0;  // the current try's highest count
  // the current try's half seconds of touching: where the one under way began, how long it has touched, and the
  // falls of the last ones (0: it did not fall)
  double bin_start_J_ = 0.0, bin_touched_s_ = 0.0;
  std::vector<double> falls_;
  double last_t_s_ = 0.0;
  bool last_touching_ = false;
  std::size_t written_ = 0;
  std::optional<GuidedGains> request_;
  // the last frame's settings, for a step's request
  double K_ = 0.0, B_ = 0.0;
  double buzz_K_ = 0.0, quiet_B_ = -1.0;
  bool controller_held_ = false, controller_tried_ = false;
  bool touched_ = false;
  std::uint32_t fault_count_ = 0;  // the last frame's
  double settled_at_s_ = -1.0;     // when the last disturbance ended and the settling began  // the touch step's: a judged touch
};

}  // namespace falconry::app
