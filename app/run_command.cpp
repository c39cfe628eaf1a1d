#include "app/run_command.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <fstream>
#include <memory>
#include <ostream>
#include <vector>

#include "devices/falcon_driver.hpp"
#include "devices/falcon_emulator.hpp"
#include "devices/ftdi_transport.hpp"
#include "devices/scripted_hand.hpp"
#include "engine/clock.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/plot.hpp"
#include "engine/safety.hpp"
#include "scenes/virtual_wall.hpp"

namespace falconry::app {

using namespace falconry::devices;

namespace {

std::atomic<engine::HapticLoop*> g_running_loop{nullptr};

extern "C" void on_interrupt(int) {
  if (auto* loop = g_running_loop.load()) loop->stop();
}

// One row of the run's CSV, filled in the tick without allocating.
struct Sample {
  double t_s;
  Vec3 position_m, velocity_m_s, force_N, hand_force_N;
  double penetration_m;
  std::array<std::int16_t, 3> commands, encoders;
  std::uint8_t buttons;
  bool valid;
};

// The emulator needs no Novint image; it echoes whatever it is sent. A
// generated stand-in of the real image's size lets the handshake run byte for byte.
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

Status write_csv(const std::filesystem::path& path, const std::vector<Sample>& rows) {
  std::ofstream f(path);
  if (!f) return Status::error("cannot write '" + path.string() + "'");
  f << "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,fx_N,fy_N,fz_N,penetration_m,"
       "cmd1,cmd2,cmd3,enc1,enc2,enc3,buttons,hand_fx_N,hand_fy_N,hand_fz_N,pose_valid\n";
  f.precision(9);
  for (const Sample& s : rows) {
    f << s.t_s;
    for (const Vec3* v : {&s.position_m, &s.velocity_m_s, &s.force_N}) f << ',' << v->x() << ',' << v->y() << ',' << v->z();
    f << ',' << s.penetration_m;
    for (auto c : s.commands) f << ',' << c;
    for (auto e : s.encoders) f << ',' << e;
    f << ',' << int(s.buttons);
    f << ',' << s.hand_force_N.x() << ',' << s.hand_force_N.y() << ',' << s.hand_force_N.z();
    f << ',' << (s.valid ? 1 : 0) << '\n';
  }
  f.flush();
  if (!f) return Status::error("writing '" + path.string() + "' failed (disk full?)");
  return Status::ok();
}

// Position, force and the wall's force law of the run, one panel each.
Status write_plot(const std::filesystem::path& path, const std::vector<Sample>& rows) {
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
  for (const Sample& s : rows) {
    if (!s.valid) continue;
    for (int k = 0; k < 3; ++k) {
      position.series[k].x.push_back(s.t_s);
      position.series[k].y.push_back(1e3 * s.position_m[k]);
      force.series[k].x.push_back(s.t_s);
      force.series[k].y.push_back(s.force_N[k]);
    }
    force.series[3].x.push_back(s.t_s);
    force.series[3].y.push_back(s.hand_force_N.x());
    if (s.penetration_m > 0) {
      wall.series[0].x.push_back(1e3 * s.penetration_m);
      wall.series[0].y.push_back(s.force_N.x());
    } else if (!wall.series[0].y.empty() && std::isfinite(wall.series[0].y.back())) {
      // a break between contacts, so they are not joined by a line
      wall.series[0].x.push_back(NAN);
      wall.series[0].y.push_back(NAN);
    }
  }
  return engine::write_png(path, engine::render_plot({position, force, wall}, 1200, 1200));
}

// how many rows are kept in memory for the CSV (ten minutes at 1 kHz)
constexpr std::size_t kMaxRows = 600'000;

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

  std::error_code ec;
  std::filesystem::create_directories(cfg.out, ec);
  if (ec) {
    err << "falconry: cannot create output folder '" << cfg.out.string() << "': " << ec.message() << '\n';
    return 2;
  }

  std::unique_ptr<Clock> clock;
  if (options.clock == "simulated") clock = std::make_unique<engine::SimulatedClock>();
  else clock = std::make_unique<engine::RealTimeClock>(std::chrono::microseconds(options.spin_us));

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

  if (options.clock == "real") out << "real-time: " << engine::request_realtime().to_string() << std::endl;

  const std::size_t expected = static_cast<std::size_t>(cfg.duration_s * cfg.rate_hz) + 2;
  std::vector<Sample> rows;
  rows.reserve(std::min(expected, kMaxRows));
  std::uint64_t dropped_rows = 0;

  engine::ForceGuard guard(cfg.limits);
  engine::HapticLoop loop(*clock, engine::LoopOptions{cfg.rate_hz});
  const Nanos t0 = clock->now();
  guard.start(t0);
  g_running_loop.store(&loop);
  auto previous_handler = std::signal(SIGINT, on_interrupt);

  loop.run(std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(cfg.duration_s)),
           [&](const engine::HapticLoop::TickInfo& tick) {
             driver.read(tick.now);
             const FalconState& st = driver.state();
             scenes::WallContact contact;
             if (st.position_valid) contact = scenes::wall_force(cfg.wall, st.position_m, st.velocity_m_s);
             driver.write(guard.filter(contact.force_N, tick.now));
             if (rows.size() < rows.capacity()) {
               rows.push_back(Sample{to_seconds(tick.now - t0), st.position_m, st.velocity_m_s, st.force_N,
                                     hand ? hand->last_force_N() : Vec3::Zero(), contact.penetration_m,
                                     st.commands.counts, st.encoder, st.buttons, st.position_valid});
             } else {
               ++dropped_rows;
             }
             return st.connected();
           });

  std::signal(SIGINT, previous_handler);
  g_running_loop.store(nullptr);
  driver.deactivate();

  const FalconState& st = driver.state();
  out << "loop: " << loop.statistics().summary().to_string() << '\n';
  out << "device: " << st.reports << " reports, " << st.fk_failures << " kinematics faults, " << st.saturated_ticks
      << " saturated ticks, " << st.discarded_bytes << " garbage bytes skipped, " << guard.non_finite_count()
      << " non-finite forces\n";
  if (emulator) out << "emulator: " << emulator->commands_received() << " commands received\n";

  const auto csv = cfg.out / "falcon_run.csv";
  if (Status s = write_csv(csv, rows); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  out << "wrote " << rows.size() << " rows to " << csv.string() << '\n';
  const auto png = cfg.out / "falcon_run.png";
  if (Status s = write_plot(png, rows); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  out << "wrote " << png.string() << '\n';
  if (dropped_rows) out << "note: " << dropped_rows << " rows past the first " << kMaxRows << " were not kept\n";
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
