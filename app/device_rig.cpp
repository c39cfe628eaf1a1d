#include "app/device_rig.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "app/device_config.hpp"
#include "devices/composite/dual_falcon_device.hpp"
#include "devices/composite/falcon_wrist_device.hpp"
#include "devices/falcon/falcon_device.hpp"
#include "devices/falcon/falcon_driver.hpp"
#include "devices/emulation/falcon_emulator.hpp"
#include "devices/transport/ftdi_transport.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "devices/wrist/wrist_driver.hpp"
#include "devices/wrist/wrist_emulator.hpp"
#include "devices/transport/wrist_usb_transport.hpp"
#include "core/clock.hpp"

namespace falconry::app {

using namespace falconry::devices;

namespace {

const FalconModel& model() {
  static const FalconModel m;
  return m;
}

struct Named {
  const char* name;
  DeviceChoice choice;
};

const Named kDevices[] = {
    {"emulated", {DeviceKind::kFalcon, true}},
    {"falcon", {DeviceKind::kFalcon, false}},
    {"emulated-dual-falcon", {DeviceKind::kDualFalcon, true}},
    {"dual-falcon", {DeviceKind::kDualFalcon, false}},
    {"emulated-falcon-wrist", {DeviceKind::kFalconWrist, true}},
    {"falcon-wrist", {DeviceKind::kFalconWrist, false}},
};

// what a failed real device's message ends with: the emulated one of its kind
std::string emulated_instead(DeviceKind kind) {
  for (const Named& d : kDevices)
    if (d.choice.emulated && d.choice.kind == kind)
      return std::string(" (without the hardware: --device ") + d.name + ")";
  return {};
}

// a sweep along x through every axis' index, repeated until the hand takes over
Vec3 homing_strokes(double t) { return Vec3(0.03 * std::sin(M_PI * t) - 0.015, 0.0, 0.0); }
// the hand moves from the strokes to its target over this long, not in a jump
constexpr double kTakeOver_s = 0.5;

}  // namespace

std::vector<std::uint8_t> stand_in_image() {
  std::vector<std::uint8_t> image(8500);
  std::uint32_t x = 0x2545F491u;
  for (auto& b : image) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    b = static_cast<std::uint8_t>(x);
  }
  return image;
}

const std::vector<std::string>& device_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"auto"};
    for (const Named& d : kDevices) n.emplace_back(d.name);
    return n;
  }();
  return names;
}

Status parse_device(const std::string& name, DeviceChoice& choice) {
  if (name == "auto") {
    std::string usb_error;
    choice = DeviceChoice{DeviceKind::kFalcon, list_falcons(usb_error).empty()};
    return Status::ok();
  }
  for (const Named& d : kDevices)
    if (name == d.name) {
      choice = d.choice;
      return Status::ok();
    }
  std::string all;
  for (const std::string& n : device_names()) all += (all.empty() ? "" : ", ") + n;
  return Status::error("unknown device '" + name + "'; the devices are: " + all);
}

std::string device_name(const DeviceChoice& c) {
  for (const Named& d : kDevices)
    if (d.choice.kind == c.kind && d.choice.emulated == c.emulated) return d.name;
  return "?";
}

// Owns the parts; members are destroyed in reverse order: device, drivers, transports.
struct DeviceRig::Parts {
  std::vector<std::unique_ptr<FalconTransport>> falcon_transports;
  std::vector<FalconEmulator*> emulators;  // the transports, when emulated
  std::vector<std::unique_ptr<ScriptedHand>> grip_hands;
  std::unique_ptr<ByteStream> wrist_stream;
  std::unique_ptr<devices::WristHand> wrist_hand;
  std::vector<std::unique_ptr<FalconDriver>> falcons;
  std::unique_ptr<WristDriver> wrist;
  WristParams wrist_params;
  DualFalconGeometry geometry;
  std::unique_ptr<HapticDevice> device;
};

void DeviceRig::press_buttons(std::uint8_t buttons) {
  if (!parts_->emulators.empty()) parts_->emulators.front()->set_buttons(buttons);
}

DeviceRig::~DeviceRig() {
  if (device_) device_->stop();
}

std::unique_ptr<DeviceRig> DeviceRig::create(const RigOptions& o, Status& status) {
  std::unique_ptr<DeviceRig> rig(new DeviceRig());
  rig->options_ = o;
  rig->parts_ = std::make_unique<Parts>();
  Parts& p = *rig->parts_;
  const bool emulated = o.choice.emulated;
  if (o.clock != "real" && o.clock != "simulated") {
    status = Status::error("the clock must be real or simulated (got '" + o.clock + "')");
    return nullptr;
  }
  if (o.clock == "simulated" && !emulated) {
    status = Status::error("the simulated clock only works with emulated devices");
    return nullptr;
  }
  if (o.clock == "simulated") rig->clock_ = std::make_unique<SimulatedClock>();
  else rig->clock_ = std::make_unique<RealTimeClock>(std::chrono::microseconds(o.spin_us));
  Clock& clock = *rig->clock_;

  const int falcon_count = o.choice.kind == DeviceKind::kDualFalcon ? 2 : 1;
  DualFalconGeometry geometry = seed_dual_falcon_geometry();
  engine::SphericalConstraint constraint;
  if (o.choice.kind == DeviceKind::kDualFalcon) {
    if (Status s = load_dual_falcon(asset_path("devices/dual_falcon.toml"), geometry, &constraint); !s) {
      status = s;
      return nullptr;
    }
  }
  p.geometry = geometry;
  if (o.choice.kind == DeviceKind::kFalconWrist) {
    if (Status s = load_falcon_wrist(asset_path("devices/falcon_wrist.toml"), p.wrist_params); !s) {
      status = s;
      return nullptr;
    }
  }

  if (emulated) {
    rig->hand_ = std::make_unique<devices::OperatorHand>(o.script);
    devices::OperatorHand* hand = rig->hand_.get();
    const Nanos start = clock.now();
    const WristParams wp = p.wrist_params;
    for (int i = 0; i < falcon_count; ++i) {
      // each grip's target from the tool pose the hand holds
      auto since = std::make_shared<double>(-1.0);  // when the hand took over
      HandTrajectory grip = [hand, i, geometry, wp, kind = o.choice.kind, since](double t) -> Vec3 {
        if (!hand->in_control()) return homing_strokes(t);
        if (*since < 0.0) *since = t;
        const devices::HandPose pose = hand->target(t);
        Vec3 aim;
        if (kind == DeviceKind::kFalcon) aim = pose.position_m;
        else if (kind == DeviceKind::kFalconWrist) aim = falcon_from_tool_m(wp, pose.position_m + tool_home_device_m(wp));
        else aim = grips_for_pose(geometry, pose.position_m, pose.orientation)[static_cast<std::size_t>(i)];
        // from where the strokes left the grip
        const double w = std::clamp((t - *since) / kTakeOver_s, 0.0, 1.0);
        return (1.0 - w) * homing_strokes(*since) + w * aim;
      };
      auto emulator = std::make_unique<FalconEmulator>(model(), clock);
      p.grip_hands.push_back(std::make_unique<ScriptedHand>(model(), std::move(grip), start, o.hand.grip));
      if (!o.hand.holds) {
        // no hand: it lets go over the take-over, from where homing left it
        p.grip_hands.back()->set_grip_strength([hand, since](double t) {
          return hand->in_control() && *since >= 0.0 ? 1.0 - (t - *since) / kTakeOver_s : 1.0;
        });
      }
      emulator->set_actor(p.grip_hands.back().get());
      p.emulators.push_back(emulator.get());
      p.falcon_transports.push_back(std::move(emulator));
    }
    if (o.choice.kind == DeviceKind::kFalconWrist) {
      // the operator holds the handle at its working pose (not the zero pose,
      // the wrist's singularity)
      WristEmulatorOptions wo;
      wo.initial_q_rad = p.wrist_params.home_rad;
      auto wrist = std::make_unique<WristEmulator>(p.wrist_params, clock, wo);
      p.wrist_hand = std::make_unique<devices::WristHand>(*hand, p.wrist_params, start, o.hand);
      wrist->set_actor(p.wrist_hand.get());
      p.wrist_stream = std::move(wrist);
    }
    std::vector<const ScriptedHand*> grips;
    for (const auto& g : p.grip_hands) grips.push_back(g.get());
    rig->probe_ = std::make_unique<EmulatedHands>(std::move(grips),
                                                  o.choice.kind == DeviceKind::kDualFalcon ? &p.geometry : nullptr,
                                                  p.wrist_hand.get());
  } else {
    const std::string serials[2] = {o.serial, o.serial_2};
    for (int i = 0; i < falcon_count; ++i) {
      Status s;
      auto t = FtdiTransport::open(serials[i], s);
      if (!t) {
        status = Status::error((falcon_count == 2 ? std::string("Falcon ") + std::to_string(i + 1) + " of the stylus: "
                                                  : std::string()) +
                               s.message() + emulated_instead(o.choice.kind));
        return nullptr;
      }
      p.falcon_transports.push_back(std::move(t));
    }
    if (o.choice.kind == DeviceKind::kFalconWrist) {
      Status s;
      p.wrist_stream = WristUsbTransport::open(o.wrist_serial, s);
      if (!p.wrist_stream) {
        status = Status::error(s.message() + emulated_instead(o.choice.kind));
        return nullptr;
      }
    }
  }

  // the firmware after the USB devices: without a Falcon, that is what to say first
  std::vector<std::uint8_t> image;
  if (!emulated || !o.firmware.empty()) {
    FirmwareImage file;
    if (Status s = read_firmware_file(o.firmware, file); !s) {
      status = s;
      return nullptr;
    }
    image = file.bytes;
    rig->image_source_ = file.source;
  } else {
    image = stand_in_image();
    rig->image_source_ = "a stand-in for the emulator";
  }

  FalconDriverOptions falcon_options;
  falcon_options.silence = o.silence;
  for (auto& t : p.falcon_transports) p.falcons.push_back(std::make_unique<FalconDriver>(model(), *t, falcon_options));
  switch (o.choice.kind) {
    case DeviceKind::kFalcon:
      p.device = std::make_unique<FalconDevice>(*p.falcons[0], image);
      break;
    case DeviceKind::kDualFalcon:
      p.device = std::make_unique<DualFalconDevice>(
          std::array<FalconDriver*, 2>{p.falcons[0].get(), p.falcons[1].get()}, geometry, image);
      rig->constraint_ = std::make_unique<engine::StylusSphericalConstraint>(geometry, constraint);
      break;
    case DeviceKind::kFalconWrist:
      WristDriverOptions wrist_options;
      wrist_options.silence = o.silence;
      p.wrist = std::make_unique<WristDriver>(p.wrist_params, *p.wrist_stream, wrist_options);
      p.device = std::make_unique<FalconWristDevice>(*p.falcons[0], *p.wrist, p.wrist_params, image);
      break;
  }
  rig->device_ = p.device.get();
  status = Status::ok();
  return rig;
}

Status DeviceRig::start(const devices::StartProgress& progress) {
  if (progress) progress("firmware image: " + image_source_);
  Status s = device_->start(*clock_, progress);
  status_.clear();
  for (std::size_t i = 0; i < parts_->falcons.size(); ++i) {
    const FalconState& st = parts_->falcons[i]->state();
    FalconStatus f;
    f.name = falcon_name(i);
    f.phase = to_string(st.phase);
    f.firmware = st.phase != FalconPhase::opened && st.phase != FalconPhase::disconnected;
    f.homed = st.homed;
    status_.push_back(f);
  }
  wrist_status_.clear();
  if (parts_->wrist) {
    const WristState& w = parts_->wrist->state();
    wrist_status_ = parts_->wrist_stream->describe() + ": " + (w.connected() ? "answering" : "not answering") + ", " +
                    std::to_string(w.states) + " joint states by the start" +
                    (w.device_faults ? ", faults" + device_fault_text(w.device_faults) : std::string());
  }
  if (s && hand_) hand_->take_over();
  return s;
}

double DeviceRig::mechanism_damping_N_s_m(const Vec3& tool_m, const Vec3& n) const {
  const double c = MechanismParams{}.viscous_Nm_s;
  // each Falcon's grip, and the direction, in its own device frame
  std::vector<std::pair<Vec3, Vec3>> grips;
  switch (options_.choice.kind) {
    case DeviceKind::kFalcon:
      grips.emplace_back(tool_m, n);
      break;
    case DeviceKind::kFalconWrist:
      grips.emplace_back(falcon_from_tool_m(parts_->wrist_params, tool_m + tool_home_device_m(parts_->wrist_params)), n);
      break;
    case DeviceKind::kDualFalcon: {
      const std::array<Vec3, 2> g = grips_for_pose(parts_->geometry, tool_m, Eigen::Quaterniond::Identity());
      for (std::size_t i = 0; i < 2; ++i)
        grips.emplace_back(g[i], parts_->geometry.falcons[i].device_R_falcon.transpose() * n);
      break;
    }
  }
  double b = 0.0;
  for (const auto& [grip, along] : grips) {
    FalconIk ik;
    if (inverse_kinematics(model(), device_to_mechanism(model(), grip), ik) != IkStatus::ok)
      return std::numeric_limits<double>::quiet_NaN();
    b += c * (ik.dtheta_dx * device_vector_to_mechanism(along)).squaredNorm();
  }
  return b;
}

std::vector<const engine::VirtualFixture*> DeviceRig::fixtures() const {
  if (!constraint_) return {};
  return {constraint_.get()};
}

void DeviceRig::keep_in_reach(devices::HandPose& aim) const {
  if (!constraint_) return;
  const engine::SphericalConstraint& sphere = constraint_->constraint();
  const double inside_m = sphere.radius_m - kReachMargin_m;
  // a translation of the handle moves each grip rigidly (turned into its
  // Falcon's frame): each grip past the sphere moves the aim back by its
  // excess; a few passes settle both
  for (int pass = 0; pass < 3; ++pass) {
    const std::array<Vec3, 2> grips = grips_for_pose(parts_->geometry, aim.position_m, aim.orientation);
    for (std::size_t i = 0; i < 2; ++i) {
      const Vec3 out = grips[i] - sphere.centre_m;
      const double excess = out.norm() - inside_m;
      if (excess > 0.0)
        aim.position_m -= excess * (parts_->geometry.falcons[i].device_R_falcon * out.normalized());
    }
  }
}

std::string DeviceRig::falcon_name(std::size_t i) const {
  const std::string what = parts_->falcon_transports[i]->describe();
  return parts_->falcons.size() == 2 ? "Falcon " + std::to_string(i + 1) + " of the stylus (" + what + ")" : what;
}

std::string DeviceRig::report() const {
  std::string r;
  for (std::size_t i = 0; i < parts_->falcons.size(); ++i) {
    const FalconState& st = parts_->falcons[i]->state();
    r += falcon_name(i) + ": " + std::to_string(st.reports) + " reports, " +
         std::to_string(st.fk_failures) + " kinematics faults, " + std::to_string(st.saturated_ticks) +
         " saturated ticks, " + std::to_string(st.discarded_bytes) + " garbage bytes skipped, " +
         std::to_string(st.transport_errors) + " transfer errors, " + std::to_string(st.rejected_reports) +
         " implausible reports held, " + std::to_string(st.silences) + " silences (" + std::to_string(st.resyncs) +
         " recovered)" + (st.faults ? ", faults" + device_fault_text(st.faults) : std::string()) +
         (st.connected() ? "" : std::string(", disconnected: it ") + st.disconnect_reason);
    if (i < parts_->emulators.size())
      r += "; the emulator received " + std::to_string(parts_->emulators[i]->commands_received()) + " commands";
    r += '\n';
  }
  if (parts_->wrist) {
    const WristState& w = parts_->wrist->state();
    r += parts_->wrist_stream->describe() + ": " + std::to_string(w.states) + " states, " +
         std::to_string(w.states_lost) + " lost, " + std::to_string(w.commands_lost) + " commands lost, " +
         std::to_string(w.crc_errors) + " CRC errors, " + std::to_string(w.transport_errors) + " transfer errors, " +
         std::to_string(w.silences) + " silences, " + std::to_string(w.watchdog_clears) +
         " watchdog trips cleared when its states resumed" +
         (w.device_faults ? ", faults" + device_fault_text(w.device_faults) : std::string()) +
         (w.connected() ? "" : ", disconnected") + '\n';
  }
  return r;
}

std::string DeviceRig::describe() const { return device_->name() + (options_.choice.emulated ? ", emulated" : ""); }

}  // namespace falconry::app
