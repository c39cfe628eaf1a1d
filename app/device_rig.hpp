// Everything one haptic device needs, built by name and owned in one place:
// its clock, its transports (USB, or emulators held by an operator hand), its
// drivers and the HapticDevice the engine runs. The desktop app switches
// devices by destroying one rig and building another.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "devices/emulation/operator_hand.hpp"
#include "core/clock.hpp"
#include "devices/haptic_device.hpp"
#include "devices/reply_watch.hpp"
#include "core/status.hpp"
#include "devices/emulation/hand_probe.hpp"
#include "engine/snapshot.hpp"
#include "engine/virtual_fixture.hpp"

namespace falconry::app {

enum class DeviceKind { kFalcon, kDualFalcon, kFalconWrist };

struct DeviceChoice {
  DeviceKind kind = DeviceKind::kFalcon;
  bool emulated = true;
};

// the names the command line and the panel use
//   auto                   a Falcon if one is plugged in, else the emulated one
//   emulated | falcon      one Falcon (3-DOF), emulated or on USB
//   emulated-dual-falcon | dual-falcon     the 5-DOF stylus of two Falcons
//   emulated-falcon-wrist | falcon-wrist   the 6-DOF Falcon with its wrist
const std::vector<std::string>& device_names();
// `auto` looks on the USB bus; an unknown name is an error that lists the names
Status parse_device(const std::string& name, DeviceChoice& choice);
std::string device_name(const DeviceChoice& choice);

struct RigOptions {
  DeviceChoice choice;
  std::string clock = "real";  // real | simulated (emulated devices only)
  int spin_us = 0;
  std::filesystem::path firmware;  // needed for a real Falcon
  std::string serial;              // a real Falcon's, or the first of a stylus
  std::string serial_2;            // the stylus' second Falcon
  std::string wrist_serial;
  devices::SilencePolicy silence{};  // every part's: each Falcon, the wrist controller
  // the emulated operator: a script in headless runs, the mouse otherwise
  devices::PoseTrajectory script{};
  devices::HandFeel hand = devices::soft_hand();  // how firmly it holds the device
};

class DeviceRig {
 public:
  // builds, does not start; nullptr and `status` on bad input or a missing device
  static std::unique_ptr<DeviceRig> create(const RigOptions& options, Status& status);
  ~DeviceRig();

  // firmware, homing, activation (blocking; seconds). The operator hand of an
  // emulated device strokes through homing, then takes over.
  Status start(const devices::StartProgress& progress = {});

  devices::HapticDevice& device() { return *device_; }
  Clock& clock() { return *clock_; }
  const DeviceChoice& choice() const { return options_.choice; }
  // how many grips the hand holds the tool by: the stylus both of its own, the others one
  int grips() const { return options_.choice.kind == DeviceKind::kDualFalcon ? 2 : 1; }
  // the emulated operator, or nullptr for a real device
  devices::OperatorHand* hand() { return hand_.get(); }
  // an emulated device's buttons, as held down now (the first Falcon's: a
  // stylus reports either Falcon's); nothing on real devices
  void press_buttons(std::uint8_t buttons);
  // what the emulated hand pushes with, for the record (nullptr for a real device)
  const devices::HandProbe* hand_probe() const { return probe_.get(); }
  // An aim (the mouse's) moved back so that the stylus' grips stay kMargin_m
  // inside their spherical constraint: a hand that aims past the sphere would
  // hold the stylus against it, its couple cut at the torque limit. Other
  // devices have no constraint: the aim is left as it is.
  void keep_in_reach(devices::HandPose& aim) const;
  static constexpr double kReachMargin_m = 0.002;
  // The damping the device's own mechanism puts against the tool moving along
  // `direction` (a unit vector) at `tool_m` (the sample's position, device
  // frame), N s/m: the emulator's joint friction (MechanismParams::viscous_Nm_s
  // on each motor joint) reflected through each Falcon's Jacobian to the tool,
  //   b = c sum_i |dtheta_i/dx n_i|^2
  // (the stylus' two Falcons both move with the handle). On a real device it
  // is what the emulator assumes, not a measurement. NaN where an arm cannot reach.
  double mechanism_damping_N_s_m(const Vec3& tool_m, const Vec3& direction) const;
  // the device's virtual fixtures (the stylus' spherical constraint), for the runtime
  std::vector<const engine::VirtualFixture*> fixtures() const;
  // per Falcon, as start() left it (the haptic thread owns the drivers after):
  // firmware running and which axes homed, for the panel
  struct FalconStatus {
    std::string name;
    std::string phase;
    bool firmware = false;
    std::array<bool, 3> homed{};
  };
  const std::vector<FalconStatus>& falcons() const { return status_; }
  // the wrist controller as start() left it (empty without one), for the panel
  const std::string& wrist_status() const { return wrist_status_; }
  std::string describe() const;
  // each Falcon's and the wrist's counters, a line each (after the loop: the
  // haptic thread owns the drivers while it runs)
  std::string report() const;
  // a Falcon of the rig as the report and the panel name it (which of a stylus's two)
  std::string falcon_name(std::size_t i) const;

 private:
  DeviceRig() = default;
  struct Parts;
  RigOptions options_;
  std::unique_ptr<Clock> clock_;
  std::unique_ptr<devices::OperatorHand> hand_;
  std::unique_ptr<devices::HandProbe> probe_;
  std::unique_ptr<engine::StylusSphericalConstraint> constraint_;  // the stylus' only
  std::unique_ptr<Parts> parts_;
  devices::HapticDevice* device_ = nullptr;
  std::vector<FalconStatus> status_;
  std::string wrist_status_;
  std::string image_source_;
};

// The emulator needs no Novint image; it echoes whatever it is sent. A
// generated stand-in of the real image's size lets the handshake run byte for byte.
std::vector<std::uint8_t> stand_in_image();

}  // namespace falconry::app
