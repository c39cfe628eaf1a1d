#include "app/guided_wall.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <utility>

#include "app/config.hpp"
#include "scenes/wall/wall_scene.hpp"

namespace falconry::app {

namespace {

const char* step_name(GuidedStep s) {
  switch (s) {
    case GuidedStep::kTouch: return "touch";
    case GuidedStep::kStiffen: return "stiffen";
    case GuidedStep::kDamp: return "damp";
    case GuidedStep::kControl: return "control";
    case GuidedStep::kCompare: return "compare";
  }
  return "?";
}

// the same setting: a slider's last digit is no new try
bool same(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max({1.0, std::abs(a), std::abs(b)}); }

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char s[32];
  std::strftime(s, sizeof s, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return s;
}

// the CSV's cells are the student's name too: no comma or line break may split a row
std::string cell(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ' ';
  return s;
}

constexpr const char* kGuidedHeader =
    "who,started_utc,try,step,start_s,end_s,touched_s,K_N_m,B_N_s_m,controller,generated_mJ,buzz_mJ,verdict\n";

}  // namespace

GuidedFrame guided_frame(const engine::HapticSnapshot& s) {
  const scenes::WallView view = engine::read_view<scenes::WallView>(s);
  GuidedFrame f;
  f.t_s = s.t_s;
  f.touching = view.penetration_m > 0.0;
  f.dissipated_J = engine::dissipated_energy_J(s);
  f.K_N_m = s.params[scenes::kWallStiffness];
  f.B_N_s_m = s.params[scenes::kWallDamping];
  f.controller = s.controller_on;
  f.disturbed = engine::energy_disturbed(s);
  f.fault_count = s.fault_count + s.device_fault_count;
  f.limited = (s.faults & engine::kFaultLimited) != 0;
  return f;
}

bool GuidedTry::buzzed() const { return buzz_J > kGuidedBuzz_J && !disturbed && !at_limit(); }

bool GuidedTry::quiet() const {
  return judged() && (!buzzed() || touched_s - buzz_touched_s >= 2.0 * kGuidedJudgedTouch_s);
}

const char* GuidedTry::verdict() const {
  if (disturbed) return "disturbed";
  if (at_limit()) return "at the force limit";
  if (buzzed()) return quiet() ? "buzzed then quiet" : "buzzed";
  return judged() ? "quiet" : "too short to judge";
}

GuidedWall::GuidedWall(std::string who, std::filesystem::path csv)
    : who_(std::move(who)), csv_(std::move(csv)), started_(now_utc()) {}

void GuidedWall::observe(const GuidedFrame& f) {
  const bool changed = current_ && (!same(f.K_N_m, current_->K_N_m) || !same(f.B_N_s_m, current_->B_N_s_m) ||
                                    f.controller != current_->controller);
  if (changed) close_try();
  K_ = f.K_N_m, B_ = f.B_N_s_m;
  // a fault or a stall (one that came and went between two frames too) ends
  // the try as disturbed; the next begins once the force is back in full
  const bool disturbed = f.disturbed || f.fault_count != fault_count_;
  fault_count_ = f.fault_count;
  if (disturbed) settled_at_s_ = f.t_s;
  if (disturbed || (settled_at_s_ >= 0.0 && f.t_s - settled_at_s_ < kGuidedSettle_s)) {
    if (current_) {
      current_->disturbed = true;
      current_->end_s = f.t_s;
      close_try();
    }
    last_t_s_ = f.t_s;
    last_touching_ = false;
    return;
  }
  if (!current_) {
    if (!f.touching) {  // a try begins at the first touch with its settings
      last_t_s_ = f.t_s;
      last_touching_ = false;
      return;
    }
    GuidedTry t;
    t.step = step_;
    t.start_s = f.t_s;
    t.K_N_m = f.K_N_m, t.B_N_s_m = f.B_N_s_m;
    t.controller = f.controller;
    current_ = t;
    high_J_ = bin_start_J_ = f.dissipated_J;
    bin_touched_s_ = 0.0;
    falls_.clear();
    last_touching_ = true;
    last_t_s_ = f.t_s;
  }
  GuidedTry& t = *current_;
  if (last_touching_ && f.t_s > last_t_s_) {
    t.touched_s += f.t_s - last_t_s_;
    bin_touched_s_ += f.t_s - last_t_s_;
    if (f.limited) t.limited_s += f.t_s - last_t_s_;
  }
  t.end_s = f.t_s;
  high_J_ = std::max(high_J_, f.dissipated_J);
  t.generated_J = std::max(t.generated_J, high_J_ - f.dissipated_J);
  if (bin_touched_s_ >= kGuidedBin_s) {  // a half second of touching: did it keep generating?
    falls_.push_back(std::max(0.0, bin_start_J_ - f.dissipated_J));
    if (falls_.size() > static_cast<std::size_t>(kGuidedBuzzBins)) falls_.erase(falls_.begin());
    if (falls_.size() == static_cast<std::size_t>(kGuidedBuzzBins) &&
        std::all_of(falls_.begin(), falls_.end(), [](double v) { return v > 0.0; })) {
      double run = 0.0;
      for (double v : falls_) run += v;
      t.buzz_J = std::max(t.buzz_J, run);
      if (run > kGuidedBuzz_J) t.buzz_touched_s = t.touched_s;
    }
    bin_start_J_ = f.dissipated_J;
    bin_touched_s_ = 0.0;
  }
  last_touching_ = f.touching;
  last_t_s_ = f.t_s;
  recount();
}

void GuidedWall::recount() {
  buzz_K_ = 0.0, quiet_B_ = -1.0;
  controller_held_ = controller_tried_ = touched_ = false;
  // a closed try is quiet when it was judged and never buzzed; the one under
  // way only once it has been quiet twice that long (it may still start to buzz)
  auto count = [&](const GuidedTry& t, bool open) {
    const bool quiet = t.quiet() && (!open || t.touched_s >= 2.0 * kGuidedJudgedTouch_s);  // (quiet() has it once buzzed)
    const bool at_buzz = buzz_K_ > 0.0 && t.K_N_m >= buzz_K_ * (1.0 - 1e-6);
    switch (t.step) {
      case GuidedStep::kTouch: touched_ = touched_ || t.judged(); break;
      // the first buzz at B = 0 is the one the step asks for
      case GuidedStep::kStiffen:
        if (buzz_K_ == 0.0 && t.buzzed() && t.B_N_s_m == 0.0 && !t.controller) buzz_K_ = t.K_N_m;
        break;
      case GuidedStep::kDamp:
        // damping added: B = 0 is the buzz the step starts from
        if (at_buzz && !t.controller && t.B_N_s_m > 0.0 && quiet && (quiet_B_ < 0.0 || t.B_N_s_m < quiet_B_))
          quiet_B_ = t.B_N_s_m;
        break;
      case GuidedStep::kControl:
        controller_held_ = controller_held_ || (at_buzz && t.controller && quiet);
        controller_tried_ = controller_tried_ || (at_buzz && t.controller && t.judged());
        break;
      case GuidedStep::kCompare: break;
    }
  };
  for (const GuidedTry& t : tries_) count(t, false);
  if (current_) count(*current_, true);
}

void GuidedWall::close_try() {
  if (!current_) return;
  if (current_->touched_s >= kGuidedKeptTouch_s) tries_.push_back(*current_);
  current_.reset();
  recount();
}

const char* GuidedWall::heading() const {
  switch (step_) {
    case GuidedStep::kTouch: return "Touch the wall";
    case GuidedStep::kStiffen: return "Raise the stiffness until it buzzes";
    case GuidedStep::kDamp: return "Add damping until the buzz stops";
    case GuidedStep::kControl: return "Take the damping away; try the passivity controller";
    case GuidedStep::kCompare: return "What you found";
  }
  return "";
}

std::string GuidedWall::text() const {
  char t[600];
  switch (step_) {
    case GuidedStep::kTouch:
      return touched_ ? "Felt it. That is K and B at work: the spring pushes back, the damper resists the push."
                      : "Push the grip into the wall (left-drag toward it, or the wheel) and hold it there a second.";
    case GuidedStep::kStiffen:
      if (buzz_K_ > 0.0) {
        std::snprintf(t, sizeof t, "It buzzed at K = %.0f N/m: the energy plot kept falling. Holding each sample "
                                   "makes energy, and past this K the hand cannot take it all up.", buzz_K_);
        return t;
      }
      return "B is now 0. Raise K a step (the slider, or type it) and push lightly into the wall (the force under "
             "its limit); again, until the wall buzzes and the energy plot keeps falling.";
    case GuidedStep::kDamp:
      if (quiet_B_ >= 0.0) {
        std::snprintf(t, sizeof t, "Quiet again at B = %.2f N s/m: the damper takes up what the hold makes.", quiet_B_);
        return t;
      }
      std::snprintf(t, sizeof t, "K stays at %.0f N/m. Raise B a little at a time, touching after each, until a "
                                 "touch stays quiet.", buzz_K_);
      return buzz_K_ > 0.0 ? t : "Find a buzz first (the step before), or raise B at any K and watch the energy.";
    case GuidedStep::kControl:
      if (controller_held_) return "Quiet with B = 0: the controller damped only while the observer counted energy made.";
      if (controller_tried_)
        return "Still buzzing with the controller: a buzz that swings in a few samples outruns a damper that acts a "
               "sample late. Try it at a K just past the buzz.";
      return "B is back to 0 and the count starts from here. Tick \"passivity controller\" below and push into the "
             "wall again: does it hold?";
    case GuidedStep::kCompare: {
      std::string s = "Buzz at B = 0: ";
      s += buzz_K_ > 0.0 ? (std::snprintf(t, sizeof t, "K = %.0f N/m", buzz_K_), t) : "not found";
      s += ". Quiet with damping: ";
      s += quiet_B_ >= 0.0 ? (std::snprintf(t, sizeof t, "B = %.2f N s/m", quiet_B_), t) : "not found";
      s += ". The controller: ";
      s += controller_held_ ? "held it" : controller_tried_ ? "tried, still buzzed" : "not tried";
      if (const std::size_t d = disturbed_tries())
        s += ". " + std::to_string(d) + " tries were disturbed by a fault or a stall of the loop and not judged";
      return s + ". " + tries_text(tries_.size()) + " kept in " + csv_.string() + (current_ ? ", and one under way." : ".");
    }
  }
  return "";
}

bool GuidedWall::step_done() const {
  switch (step_) {
    case GuidedStep::kTouch: return touched_;
    case GuidedStep::kStiffen: return buzz_K_ > 0.0;
    case GuidedStep::kDamp: return quiet_B_ >= 0.0;
    case GuidedStep::kControl: return controller_held_;
    case GuidedStep::kCompare: return true;
  }
  return false;
}

void GuidedWall::enter(GuidedStep s) {
  close_try();
  step_ = s;
  // each step starts from the gains it is about
  switch (s) {
    case GuidedStep::kStiffen: request_ = GuidedGains{K_, 0.0, false}; break;
    case GuidedStep::kDamp:
      if (buzz_K_ > 0.0) request_ = GuidedGains{buzz_K_, 0.0, false};
      break;
    case GuidedStep::kControl:
      if (buzz_K_ > 0.0) request_ = GuidedGains{buzz_K_, 0.0, true};
      break;
    default: break;
  }
}

void GuidedWall::next() {
  if (step_ != GuidedStep::kCompare) enter(static_cast<GuidedStep>(static_cast<int>(step_) + 1));
}

void GuidedWall::back() {
  if (step_ != GuidedStep::kTouch) enter(static_cast<GuidedStep>(static_cast<int>(step_) - 1));
}

std::size_t GuidedWall::disturbed_tries() const {
  return static_cast<std::size_t>(std::count_if(tries_.begin(), tries_.end(), [](const GuidedTry& t) { return t.disturbed; }));
}

std::optional<GuidedGains> GuidedWall::take_request() { return std::exchange(request_, std::nullopt); }

Status GuidedWall::flush() {
  if (written_ == tries_.size()) return Status::ok();
  std::error_code ec;
  bool fresh = !std::filesystem::exists(csv_, ec) || std::filesystem::file_size(csv_, ec) == 0;
  if (!fresh && written_ == 0) {
    // another program's file, or an older layout: a file of its own beside it, never rows under another header
    std::ifstream old(csv_);
    std::string header;
    std::getline(old, header);
    if (header + '\n' != kGuidedHeader) {
      csv_ = next_free_path(csv_.string());
      fresh = true;
    }
  }
  auto waiting = [&] {
    std::string w(" ");  // appended (GCC 12 warns falsely about " " + a string at -O3)
    w.append(tries_text(unwritten())).append(" of the guided demo ").append(unwritten() == 1 ? "waits" : "wait");
    return w.append(" to be written");
  };
  std::ofstream f(csv_, std::ios::app);
  if (!f) return Status::error(csv_.string() + ": cannot be written (" + std::strerror(errno) + ");" + waiting());
  if (fresh) f << kGuidedHeader;
  f << unwritten_rows();
  f.flush();
  if (!f) return Status::error(csv_.string() + ": writing failed (" + std::strerror(errno) + "; a full disk?);" + waiting());
  written_ = tries_.size();
  return Status::ok();
}

std::string GuidedWall::unwritten_rows() const {
  std::ostringstream f;
  for (std::size_t i = written_; i < tries_.size(); ++i) {
    const GuidedTry& t = tries_[i];
    f << cell(who_) << ',' << started_ << ',' << i + 1 << ',' << step_name(t.step) << ',' << t.start_s << ',' << t.end_s
      << ',' << t.touched_s << ',' << t.K_N_m << ',' << t.B_N_s_m << ',' << int(t.controller) << ','
      << 1e3 * t.generated_J << ',' << 1e3 * t.buzz_J << ',' << t.verdict() << '\n';
  }
  return f.str();
}

std::string GuidedWall::header() { return kGuidedHeader; }

std::string tries_text(std::size_t n) { return std::to_string(n) + (n == 1 ? " try" : " tries"); }

Status GuidedWall::finish() {
  close_try();
  return flush();
}

}  // namespace falconry::app
