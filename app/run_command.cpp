#include "app/run_command.hpp"

#include <cmath>
#include <ostream>
#include <vector>

#include "app/session.hpp"
#include "devices/falcon/falcon_firmware.hpp"
#include "devices/transport/ftdi_transport.hpp"
#include "engine/plot.hpp"
#include "scenes/wall/wall_scene.hpp"

namespace falconry::app {

using namespace falconry::devices;

namespace {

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
    const double penetration_m = engine::read_view_member(s, &scenes::WallView::penetration_m);
    if (penetration_m > 0) {
      wall.series[0].x.push_back(1e3 * penetration_m);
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
    "penetration_m", "joint1_Nm", "joint2_Nm", "joint3_Nm", "cmd1", "cmd2", "cmd3", "buttons", "hand_fx_N", "hand_fy_N",
    "hand_fz_N", "energy_J", "stored_energy_J", "pc_damping_N_s_m", "period_error_us", "compute_us", "faults",
    "device_faults"};

}  // namespace

int run_falcon(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const Config& cfg = options.config;
  std::string device = options.device;
  if (device == "auto") {
    std::string usb_error;
    device = list_falcons(usb_error).empty() ? "emulated" : "falcon";
    if (device == "emulated") out << "no Falcon connected: running the emulated Falcon\n";
  }
  if (device != "emulated" && device != "falcon") {
    err << "falconry: --device must be auto, emulated or falcon (got '" << device << "')\n";
    return 2;
  }
  if (options.clock == "simulated" && device != "emulated") {
    err << "falconry: --clock simulated only works with the emulated Falcon\n";
    return 2;
  }
  if (Status s = make_run_folder(cfg.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }

  // the wall scene on one Falcon; every row to disk, about 10 000 of them kept for the plot
  SessionOptions so;
  so.config = cfg;
  so.clock = options.clock;
  so.spin_us = options.spin_us;
  so.script = devices::scripted_pose;
  so.duration = from_seconds(cfg.duration_s);
  so.record_csv = cfg.out / "falcon_run.csv";
  so.record_fields = kRunFields;
  so.keep_every = std::max<std::size_t>(1, static_cast<std::size_t>(cfg.duration_s * cfg.rate_hz) / 10000);
  so.progress = [&out](const std::string& line) { out << line << '\n' << std::flush; };
  Session session(so);
  std::string error;
  if (!session.open("wall", device, error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  if (session.wait_started() == SessionPhase::kRunning)
    out << "running: the virtual wall for " << cfg.duration_s << " s at " << cfg.rate_hz << " Hz (Ctrl-C stops)"
        << std::endl;
  // the loop ends at the duration, on a signal, or when the device stops answering
  const int code = session.run_and_report(out, err);
  // a run that failed or was stopped says what it kept, not that it wrote
  out << (code ? "kept " : "wrote ") << session.run_rows() << (code ? " rows in " : " rows to ")
      << so.record_csv.string() << '\n';
  // the plot comes from the rows kept in memory: a CSV that failed does not cost it
  if (session.kept().empty()) return code ? code : 2;
  const auto png = cfg.out / "falcon_run.png";
  if (Status s = write_plot(png, session.kept()); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  out << "wrote " << png.string() << '\n';
  if (session.ended_disconnected()) {
    err << "falconry: the Falcon stopped answering during the run; its force was set to zero. Check the USB cable "
           "and the power supply, then start again\n";
    return 2;
  }
  return code;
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
