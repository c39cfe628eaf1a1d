#include "app/run_command.hpp"

#include "app/device_rig.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <fstream>
#include <memory>
#include <thread>
#include <ostream>
#include <vector>

#include "devices/falcon/falcon_driver.hpp"
#include "devices/emulation/falcon_emulator.hpp"
#include "devices/falcon/falcon_device.hpp"
#include "devices/transport/ftdi_transport.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "core/clock.hpp"
#include "engine/haptic_runtime.hpp"
#include "engine/plot.hpp"
#include "engine/recorder.hpp"
#include "scenes/virtual_wall.hpp"

namespace falconry::app {

using namespace falconry::devices;

namespace {

std::atomic<engine::HapticRuntime*> g_running{nullptr};

extern "C" void on_interrupt(int) {
  if (auto* runtime = g_running.load()) runtime->request_stop();
}

// Position, force and the wall's force law of the run, one panel each.
Status write_plot(const std::filesystem::path& path, const std::vector<engine::HapticSnapshot>& rows) {
  using engine::kPalette;
  using engine::PlotPanel;
  using engine::PlotSeries;
  PlotPanel position{"grip position (device frame)", "time [s]", "[mm]", {}};
  PlotPanel force{"force on the grip", "time [s]", "[N]", {}};
  PlotPanel wall{"virtual wall: force against penetration", "penetration [mm]", "[N]", {}};
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    position.series.push_back(PlotSeries{axis[k], {}, {}, kPalette[k]});
    force.series.push_back(PlotSeries{std::string("f") + axis[k] + " rendered", {}, {}, kPalette[k]});
  }
  force.series.push_back(PlotSeries{"hand fx", {}, {}, kPalette[3]});
  wall.series.push_back(PlotSeries{"fx", {}, {}, kPalette[0]});
  for (const engine::HapticSnapshot& s : rows) {
    if (s.faults & engine::kFaultKinematics) continue;
    for (int k = 0; k < 3; ++k) {
      position.series[k].x.push_back(s.t_s);
      position.series[k].y.push_back(1e3 * s.tool_position_m[k]);
      force.series[k].x.push_back(s.t_s);
      force.series[k].y.push_back(s.force_N[k]);
    }
    force.series[3].x.push_back(s.t_s);
    force.series[3].y.push_back(s.operator_force_N.x());
    if (s.scene_value > 0) {
      wall.series[0].x.push_back(1e3 * s.scene_value);
      wall.series[0].y.push_back(s.force_N.x());
    } else if (!wall.series[0].y.empty() && std::isfinite(wall.series[0].y.back())) {
      // a break between contacts, so they are not joined by a line
      wall.series[0].x.push_back(NAN);
      wall.series[0].y.push_back(NAN);
    }
  }
  return write_png(path, engine::render_plot({position, force, wall}, 1200, 1200));
}

// the CSV's columns
const std::vector<std::string> kRunFields = {
    "t_s", "tool_x_m", "tool_y_m", "tool_z_m", "tool_vx_m_s", "tool_vy_m_s", "tool_vz_m_s", "fx_N", "fy_N", "fz_N",
    "scene", "joint1_Nm", "joint2_Nm", "joint3_Nm", "cmd1", "cmd2", "cmd3", "buttons", "hand_fx_N", "hand_fy_N",
    "hand_fz_N", "period_error_us", "compute_us", "faults"};

}  // namespace

int run_falcon(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const Config& cfg = options.config;
  const FalconModel model;

  std::string device = options.device;
  if (device == "auto") {
    std::string usb_error;
    const auto found = list_falcons(usb_error);
    device = found.empty() ? "emulated" : "falcon";
    if (found.empty()) out << "no Falcon connected: running the emulated Falcon\n";
  }
  if (device != "emulated" && device != "falcon") {
    err << "falconry: --device must be auto, emulated or falcon (got '" << device << "')\n";
    return 2;
  }
  if (options.clock == "simulated" && device != "emulated") {
    err << "falconry: --clock simulated only works with the emulated Falcon\n";
    return 2;
  }

  if (Status s = make_output_folder(cfg.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }

  std::unique_ptr<Clock> clock;
  if (options.clock == "simulated") clock = std::make_unique<SimulatedClock>();
  else clock = std::make_unique<RealTimeClock>(std::chrono::microseconds(options.spin_us));

  FirmwareImage image;
  if (!cfg.firmware.empty() || device == "falcon") {
    if (Status s = read_firmware_file(cfg.firmware, image); !s) {
      err << "falconry: " << s.message() << '\n';
      return 2;
    }
  } else {
    image.bytes = stand_in_image();
    image.source = "stand-in image for the emulator";
  }

  std::unique_ptr<FalconTransport> transport;
  std::unique_ptr<ScriptedHand> hand;
  FalconEmulator* emulator = nullptr;
  if (device == "emulated") {
    auto emu = std::make_unique<FalconEmulator>(model, *clock);
    hand = std::make_unique<ScriptedHand>(model, homing_stroke_then(exploring_circle()), clock->now());
    emu->set_actor(hand.get());
    emulator = emu.get();
    transport = std::move(emu);
  } else {
    Status s;
    transport = FtdiTransport::open(cfg.serial, s);
    if (!transport) {
      err << "falconry: " << s.message() << '\n';
      return 2;
    }
  }

  FalconDriver driver(model, *transport);
  out << "firmware: " << transport->describe() << " <- " << image.source << '\n' << std::flush;
  if (Status s = driver.load_firmware(image.bytes); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  out << "homing: pull the grip all the way out toward you, then push it all the way in\n" << std::flush;
  int last_homed = -1;
  Status homed = driver.home(*clock, HomingOptions{}, [&](const HomingProgress& p) {
    const int n = int(p.homed[0]) + int(p.homed[1]) + int(p.homed[2]);
    if (n != last_homed) out << "homing: " << n << " of 3 axes homed\n" << std::flush;
    last_homed = n;
  });
  if (!homed) {
    err << "falconry: " << homed.message() << '\n';
    return 2;
  }
  if (Status s = driver.activate(); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }

  const auto csv = cfg.out / "falcon_run.csv";
  const auto expected = static_cast<std::size_t>(cfg.duration_s * cfg.rate_hz) + 2;
  Status recording;
  // every row to disk; about 10 000 of them kept for the plot
  engine::Recorder recorder(csv, kRunFields, recording, std::max<std::size_t>(1, expected / 10000));
  if (!recording) {
    err << "falconry: " << recording.message() << '\n';
    return 2;
  }

  // the scene: a virtual wall; its penetration goes into each snapshot
  // (written and read on the haptic thread only)
  double penetration_m = 0.0;
  engine::RuntimeOptions ro;
  ro.rate_hz = cfg.rate_hz;
  ro.limits = cfg.limits;
  ro.request_realtime = options.clock == "real";
  ro.cpu = options.clock == "real" ? cfg.haptic_cpu : -1;
  ro.duration = from_seconds(cfg.duration_s);
  ro.annotate = [&](engine::HapticSnapshot& s) {
    s.scene_value = penetration_m;
    s.operator_force_N = hand ? hand->last_force_N() : Vec3::Zero();
  };
  FalconDevice falcon(driver, {});  // brought up above, with the homing prompts
  engine::HapticRuntime runtime(
      *clock, falcon,
      [&](const DeviceSample& s, double, double) {
        const scenes::WallContact c = scenes::wall_force(cfg.wall, s.position_m, s.velocity_m_s);
        penetration_m = c.penetration_m;
        return Wrench{c.force_N, Vec3::Zero()};
      },
      ro);

  out << "running: the virtual wall for " << cfg.duration_s << " s at " << cfg.rate_hz << " Hz (Ctrl-C stops)"
      << std::endl;
  g_running.store(&runtime);
  auto previous_handler = std::signal(SIGINT, on_interrupt);
  runtime.start(&recorder);
  // the loop ends at the duration, on Ctrl-C, or when the device stops answering
  while (runtime.running()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  runtime.stop();
  std::signal(SIGINT, previous_handler);
  g_running.store(nullptr);

  const FalconState& st = driver.state();
  if (const auto rt = runtime.realtime()) out << "real-time: " << rt->to_string() << '\n';
  out << "loop: " << runtime.summary().to_string() << '\n';
  out << "device: " << st.reports << " reports, " << st.fk_failures << " kinematics faults, " << st.saturated_ticks
      << " saturated ticks, " << st.discarded_bytes << " garbage bytes skipped, "
      << runtime.guard().non_finite_count() << " non-finite forces\n";
  if (emulator) out << "emulator: " << emulator->commands_received() << " commands received\n";

  const Status recorded = recorder.stop();
  out << "wrote " << recorder.written() << " rows to " << csv.string() << '\n';
  const auto png = cfg.out / "falcon_run.png";
  if (Status s = write_plot(png, recorder.kept()); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  out << "wrote " << png.string() << '\n';
  if (!recorded) {
    err << "falconry: " << recorded.message() << '\n';
    return 2;
  }
  if (!st.connected()) {
    err << "falconry: " << transport->describe()
        << " stopped answering during the run; its force was set to zero. Check the USB cable and the power "
           "supply, then start again\n";
    return 2;
  }
  return 0;
}

int run_devices(std::ostream& out, std::ostream& err) {
  std::string usb_error;
  const auto found = list_falcons(usb_error);
  if (!usb_error.empty()) {
    err << "falconry: " << usb_error << '\n';
    return 2;
  }
  if (found.empty()) {
    out << "no Falcon connected (looked for USB 0403:cb48). Check the cable and that the power supply is "
           "plugged in; in a virtual machine, pass the device through.\n";
    return 0;
  }
  int problems = 0;
  for (const FalconUsbDevice& d : found) {
    out << "bus " << d.bus << " device " << d.address << ": ";
    if (!d.accessible) {
      out << d.problem << '\n';
      ++problems;
      continue;
    }
    out << "serial " << (d.serial.empty() ? "(none)" : d.serial);
    Status s;
    auto transport = FtdiTransport::open(d.serial, s);
    if (!transport) {
      out << ", cannot open: " << s.message() << '\n';
      ++problems;
      continue;
    }
    out << (firmware_running(*transport) ? ", firmware running\n"
                                         : ", no firmware running (it is loaded at start; see --firmware)\n");
  }
  return problems ? 2 : 0;
}

}  // namespace falconry::app
