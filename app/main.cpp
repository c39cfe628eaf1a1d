// falconry: the command line.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <initializer_list>
#include <iostream>
#include <utility>

#include "app/config.hpp"
#include "app/device_config.hpp"
#include "app/device_rig.hpp"
#include "app/demo_command.hpp"
#include "app/experiment_command.hpp"
#include "app/teleop_command.hpp"
#include "app/teleop_delay.hpp"
#include "app/headless_command.hpp"
#include "app/kin_command.hpp"
#include "app/window_app.hpp"
#include "core/text.hpp"
#include "app/params_command.hpp"
#include "scenes/registry.hpp"
#include "app/run_command.hpp"
#include "app/session.hpp"
#include "devices/falcon/falcon_model.hpp"
#include "engine/link_impairment.hpp"
#include "engine/teleop_channel.hpp"

namespace {

int falconry_main(int argc, char** argv) {
  using namespace falconry;
  CLI::App cli{"Falconry: haptics for Novint Falcons and the multi-DOF devices built from them"};
  cli.require_subcommand(0, 1);

  // a number as it is written in decimal: CLI11 reads 0x10 as 16, and says a
  // word is "not in range"
  const CLI::Validator decimal(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        std::strtod(text.c_str(), &end);
        if (text.empty() || text.find_first_of("xX") != std::string::npos || end != text.c_str() + text.size())
          return "'" + text + "' is not a decimal number";
        return {};
      },
      "");
  std::string config_path;
  std::string firmware, serial, out_dir;
  double duration_s = -1, rate_hz = -1;
  app::RunOptions run;
  cli.add_option("--config", config_path, "configuration file (TOML; see assets/config/falconry.toml)");
  cli.add_option("--device", run.device, "the haptic device (run: auto, emulated or falcon)")
      ->check(CLI::IsMember(app::device_names()))
      ->capture_default_str();
  std::string scene = "wall";
  cli.add_option("--scene", scene, "the virtual environment (teleop's default: needle)")
      ->check(CLI::IsMember(scenes::scene_names()))
      ->capture_default_str();
  cli.add_option("--firmware", firmware, "Novint's firmware image (needed for a real Falcon)");
  cli.add_option("--serial", serial, "which Falcon, by USB serial number (default: the first)");
  cli.add_option("--duration", duration_s, "seconds to run (an experiment: at most " + std::to_string(static_cast<int>(app::kMaxKeptDurationS)) + ")")
      ->check(decimal)
      ->check(CLI::Range(app::kMinDurationS, app::kMaxDurationS));
  cli.add_option("--rate", rate_hz, "haptic rate in Hz")
      ->check(decimal)
      ->check(CLI::Range(engine::kMinRateHz, engine::kMaxRateHz));
  int haptic_cpu = -2;
  cli.add_option("--haptic-cpu", haptic_cpu, "pin the haptic thread to this CPU (-1: do not pin)")
      ->check(CLI::Range(-1, app::kMaxCpu));
  cli.add_option("--out", out_dir, "folder for everything a run writes: CSVs, plots, frames, screenshots, recordings");
  cli.add_option("--clock", run.clock,
                 "real, or simulated (emulated devices only: runs as fast as it can); default: real, but simulated "
                 "for a headless run")
      ->check(CLI::IsMember({"real", "simulated"}));
  cli.add_option("--spin", run.spin_us,
                 "microseconds to busy-wait before each deadline: a tighter period for a core's worth of CPU")
      ->check(CLI::Range(0, 900));
  bool headless = false;
  cli.add_flag("--headless", headless, "no window: render frames to PNG through OSMesa (the default without a display)");
  int frames = 0;
  const int max_headless_frames = static_cast<int>(app::kMaxKeptDurationS * app::HeadlessOptions{}.fps);
  cli.add_option("--frames", frames,
                 "frames to render, then stop (headless: default 90, at most " + std::to_string(max_headless_frames) +
                     "; window: until closed)")
      ->check(CLI::Range(1, 100000));
  bool no_panel = false;
  cli.add_flag("--no-panel", no_panel, "headless frames without the panel drawn in");
  std::string ui_map, screenshot;
  cli.add_option("--ui-map", ui_map, "window: write each panel widget's rectangle to this file (UI tests)");
  cli.add_option("--screenshot", screenshot, "window: a PNG of the last frame, at exit");

  auto* run_cmd = cli.add_subcommand("run", "one Falcon in real time: firmware, homing, a virtual wall, CSV and plot");
  run_cmd->fallthrough();
  auto* experiment_cmd =
      cli.add_subcommand("experiment", "a seed paper's experiment, headless: ball-beam (seed 001), needle (seed 000), "
                                       "teleop-delay (seed 000's needle across a delayed link)");
  experiment_cmd->fallthrough();
  app::ExperimentOptions experiment;
  experiment_cmd->add_option("name", experiment.experiment, "which experiment")->required()
      ->check(CLI::IsMember({"ball-beam", "needle", "teleop-delay"}));
  app::TeleopDelayOptions teleop_delay;
  std::string delays_text = "0,5,20,50,100", channels_text = "direct,tdpa,wave";
  experiment_cmd->add_option("--delays", delays_text, "teleop-delay: the delays added each way, ms, comma-separated")
      ->capture_default_str();
  experiment_cmd->add_option("--channel", channels_text,
                             "teleop-delay: the channels to run, comma-separated: direct, tdpa (the time-domain "
                             "passivity approach), wave (wave variables)")
      ->capture_default_str();
  double jitter_ms = 0.0, reorder_ms = 1e3 * teleop_delay.impairment.reorder_s;
  experiment_cmd->add_option("--jitter-ms", jitter_ms,
                             "teleop-delay: the mean of an exponential extra delay on each packet")
      ->check(decimal);
  experiment_cmd->add_option("--loss", teleop_delay.impairment.loss, "teleop-delay: the fraction of packets lost")
      ->check(decimal);
  experiment_cmd->add_option("--loss-burst", teleop_delay.impairment.loss_burst,
                             "teleop-delay: the mean length of a run of lost packets (1: each on its own)")
      ->check(decimal);
  experiment_cmd->add_option("--reorder", teleop_delay.impairment.reorder,
                             "teleop-delay: the fraction of packets held back --reorder-ms, so later ones overtake them")
      ->check(decimal);
  experiment_cmd->add_option("--reorder-ms", reorder_ms, "teleop-delay: how long a reordered packet is held back")
      ->capture_default_str()
      ->check(decimal);
  experiment_cmd->add_option("--wave-impedance", teleop_delay.channel.wave_impedance_N_s_m,
                             "teleop-delay: the wave variables' impedance b, N s/m")
      ->capture_default_str()
      ->check(decimal);
  experiment_cmd->add_flag("--remote", teleop_delay.remote,
                           "teleop-delay: each run's slave in a process of its own ('falconry teleop slave'), over "
                           "DDS on the loopback interface, in real time");
  experiment_cmd->add_option("--domain", teleop_delay.domain, "teleop-delay --remote: the DDS domain id, 0 to 232")
      ->check(decimal)
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  experiment_cmd->add_option("--operator", experiment.operator_kind,
                             "scripted (an emulated device held by a script), still (an emulated device held at its start pose) or "
                             "human (a real device)")
      ->check(CLI::IsMember({"scripted", "still", "human"}))
      ->capture_default_str();
  experiment_cmd->add_option("--scheme", experiment.scheme,
                             "needle: uncoupled (admittance only, seed Fig. 6) or coupled (with the master/slave "
                             "coupling, Fig. 7); default: the configuration's, else uncoupled (teleop-delay: coupled, "
                             "where the delay bites)")
      ->check(CLI::IsMember({"uncoupled", "coupled"}));
  experiment_cmd->add_option("--penetrations", experiment.plan.penetrations,
                             "needle, teleop-delay: insertions the scripted operator makes (a run lasts as long as they "
                             "take)")
      ->check(CLI::Range(1, 25))
      ->capture_default_str();
  experiment_cmd->add_flag("--same-site", experiment.plan.same_site,
                           "needle: every insertion through the first one's hole (default: a new site each time)");
  experiment_cmd->add_flag("--session-csv", experiment.session_csv,
                           "also write every tick's every column to session.csv (teleop-delay: "
                           "session_<channel>_<delay>ms.csv for each run; 10-20 MB each; the figures do not need it)");
  auto* demo_cmd = cli.add_subcommand("demo", "a gain-tuning demo, headless: a CSV, a picture and a summary (--list names them)");
  demo_cmd->fallthrough();
  app::DemoOptions demo;
  bool demo_list = false;
  // the demo's name is checked by run_demo, which lists the demos and points to --list
  demo_cmd->add_option("name", demo.name, "which demo (falconry demo --list names them)");
  demo_cmd->add_flag("--list", demo_list, "every demo, with a line on what it shows");
  demo_cmd->add_option("--hand", demo.hand,
                       "zwidth: none (the device alone), soft or firm (an emulated hand holds it)")
      ->check(CLI::IsMember({"none", "soft", "firm"}))
      ->capture_default_str();
  demo_cmd->footer(
      "falconry's options, before or after 'demo':\n"
      "  --device D (default: emulated)   --rate HZ   --out DIR   --config FILE   --firmware FILE   --serial S\n"
      "(emulated devices run on simulated time; a real one in real time, and nobody holds it)");
  // falconry's own options work after a command's name too (fallthrough): say which
  run_cmd->footer(
      "falconry's options, before or after 'run':\n"
      "  --device auto|emulated|falcon   --duration S   --rate HZ   --out DIR   --clock real|simulated\n"
      "  --config FILE   --firmware FILE   --serial S   --spin US   --haptic-cpu N\n"
      "(falconry --help says what each does)");
  experiment_cmd->footer(
      "falconry's options, before or after 'experiment':\n"
      "  --device D (default: ball-beam emulated-falcon-wrist, needle emulated-dual-falcon)\n"
      "  --duration S (ball-beam; the needle's plan sets its own)   --rate HZ   --out DIR   --config FILE\n"
      "  --firmware FILE   --serial S (a real device, with --operator human)\n"
      "(the clock follows the operator: simulated for scripted and still, real for human)");
  auto* teleop_cmd = cli.add_subcommand(
      "teleop", "one end of a teleoperation link over DDS (master: the device here; slave: the scene); see docs/network.md");
  teleop_cmd->fallthrough();
  app::TeleopOptions teleop;
  teleop_cmd->add_option("role", teleop.role, "master or slave")->required()->check(CLI::IsMember({"master", "slave"}));
  teleop_cmd->add_option("--domain", teleop.dds.domain, "the DDS domain id (ROS_DOMAIN_ID), 0 to 232")
      ->check(decimal)
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  std::string teleop_channel = "tdpa";
  teleop_cmd->add_option("--channel", teleop_channel,
                         "the two-port channel: direct, tdpa (the time-domain passivity approach) or wave (wave "
                         "variables); both ends the same")
      ->check(CLI::IsMember({"direct", "tdpa", "wave"}))
      ->capture_default_str();
  teleop_cmd->add_option("--namespace", teleop.dds.topic_namespace, "the topics' namespace: rt/<namespace>/...")
      ->capture_default_str();
  teleop_cmd->add_flag("--loopback", teleop.dds.loopback,
                       "DDS on the loopback interface only, multicast off: both ends on this machine");
  teleop_cmd->add_option("--peer", teleop.dds.peers,
                         "the other machine, for discovery by unicast (a network without multicast); may repeat");
  teleop_cmd->add_option("--dds-config", teleop.dds.config_file, "a Cyclone DDS configuration file (XML)")
      ->check(CLI::ExistingFile);
  teleop_cmd->add_option("--wave-impedance", teleop.link.channel.wave_impedance_N_s_m,
                         "wave: the impedance b, N s/m (both ends the same)")
      ->check(CLI::Range(engine::ChannelSettings::kMinWaveImpedance_N_s_m,
                         engine::ChannelSettings::kMaxWaveImpedance_N_s_m))
      ->capture_default_str()
      ->check(decimal);
  double teleop_deadline_ms = 1e3 * to_seconds(teleop.link.channel.deadline);
  teleop_cmd->add_option("--deadline-ms", teleop_deadline_ms,
                         "the link is down when its newest sample is older than this: the master's force goes to zero")
      ->check(decimal)
      ->check(CLI::Range(5.0, 2000.0))
      ->capture_default_str();
  double teleop_delay_ms = 0.0, teleop_jitter_ms = 0.0, teleop_reorder_ms = 1e3 * teleop.link.impairment.reorder_s;
  teleop_cmd->add_option("--delay-ms", teleop_delay_ms, "impair the link: delay each packet this end sends")
      ->check(decimal);
  teleop_cmd->add_option("--jitter-ms", teleop_jitter_ms, "impair the link: an exponential extra delay of this mean")
      ->check(decimal);
  teleop_cmd->add_option("--loss", teleop.link.impairment.loss, "impair the link: the fraction of packets lost")
      ->check(decimal);
  teleop_cmd->add_option("--loss-burst", teleop.link.impairment.loss_burst,
                         "impair the link: the mean length of a run of lost packets")
      ->check(decimal);
  teleop_cmd->add_option("--reorder", teleop.link.impairment.reorder,
                         "impair the link: the fraction of packets held back --reorder-ms")
      ->check(decimal);
  teleop_cmd->add_option("--reorder-ms", teleop_reorder_ms, "impair the link: how long a reordered packet is held")
      ->check(decimal);
  teleop_cmd->add_option("--operator", teleop.operator_kind,
                         "a headless master's emulated hand: scripted (strokes down and up) or still")
      ->check(CLI::IsMember({"scripted", "still"}))
      ->capture_default_str();
  teleop_cmd->add_flag("--record", teleop.record, "every tick to <out>/teleop_master.csv or teleop_slave.csv");
  teleop_cmd->footer(
      "falconry's options, before or after 'teleop':\n"
      "  --scene S (default: needle)   --device D (the master's; default: auto)   --duration S (default: until "
      "Ctrl-C)\n"
      "  --rate HZ (both ends the same)   --headless (the master without a window)   --out DIR   --config FILE");
  auto* devices_cmd = cli.add_subcommand("devices", "list connected Falcons and their firmware state");
  auto* params_cmd = cli.add_subcommand(
      "params", "every scene's parameters (keys, bounds, defaults, origins) as Markdown, or a scene's settings file");
  std::string params_toml;
  params_cmd->add_option("--toml", params_toml, "print this scene's settings file (its defaults) instead")
      ->check(CLI::IsMember(scenes::scene_names()));
  auto* kin_cmd = cli.add_subcommand("kin", "kinematics of every device: JSON lines on stdin, JSON lines on stdout");
  std::string dual_path = app::asset_path("devices/dual_falcon.toml").string();
  std::string wrist_path = app::asset_path("devices/falcon_wrist.toml").string();
  kin_cmd->add_option("--dual-falcon", dual_path, "5-DOF geometry")->capture_default_str();
  kin_cmd->add_option("--falcon-wrist", wrist_path, "6-DOF wrist constants")->capture_default_str();

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help: the text must reach its reader
      const int code = cli.exit(e);
      std::cout.flush();
      if (std::cout) return code;
      std::cerr << "falconry: cannot write the help (is the disk full, or the pipe closed?)\n";
      return 2;
    }
    // a subcommand's own option given before it: say where it goes (CLI11 says only that it was not expected)
    for (const CLI::App* sub : {demo_cmd, experiment_cmd}) {
      int at = -1;
      for (int i = 1; i < argc && at < 0; ++i)
        if (sub->get_name() == argv[i]) at = i;
      for (int i = 1; i < at; ++i) {
        const std::string arg = argv[i], name = arg.substr(0, arg.find('='));
        if (name.rfind("--", 0) != 0 || cli.get_option_no_throw(name)) continue;
        const CLI::Option* own = nullptr;
        for (const CLI::Option* o : sub->get_options())
          if (o->check_lname(name.substr(2))) own = o;
        if (!own) continue;
        // the option as given, with its value when it took the next word
        std::string given = arg;
        if (own->get_type_size() > 0 && arg.find('=') == std::string::npos && i + 1 < at) given += std::string(" ") + argv[i + 1];
        const std::string word = at + 1 < argc && argv[at + 1][0] != '-' ? argv[at + 1] : "";
        std::string where = "falconry " + sub->get_name();
        if (sub == demo_cmd && name == "--list") where += " --list";
        else if (sub == demo_cmd && name == "--hand") where += " zwidth " + given;
        else where += ' ' + (word.empty() ? std::string(sub == demo_cmd ? "NAME" : "SCENE") : word) + ' ' + given;
        std::cerr << "falconry: " << name << " is an option of '" << sub->get_name() << "'"
                  << (name == "--hand" ? " zwidth (the other demos bring their own operator)" : "")
                  << ": put it after '" << sub->get_name() << (name == "--list" ? "" : sub == demo_cmd ? " NAME" : " SCENE")
                  << "', as in '" << where << "'\n";
        return 2;
      }
    }
    std::cerr << "falconry: " << printable(e.what()) << "\nrun 'falconry --help' for the options\n";
    return 2;
  }

  for (const auto& [flag, value] : {std::pair<const char*, const std::string&>{"--out", out_dir},
                                     {"--config", config_path}, {"--firmware", firmware}, {"--serial", serial},
                                     {"--ui-map", ui_map}, {"--screenshot", screenshot}}) {
    if (!cli.count(flag)) continue;
    if (has_control_character(value)) {
      std::cerr << "falconry: " << flag << " '" << printable(value)
                << "' holds a control character; give it without one\n";
      return 2;
    }
    if (value.find_first_not_of(" ") == std::string::npos) {
      std::cerr << "falconry: " << flag << " needs a value (got '" << value << "')\n";
      return 2;
    }
    // "--out --headless": the flag that was meant taken as the path
    if (value[0] == '-') {
      std::cerr << "falconry: " << flag << " '" << printable(value)
                << "' looks like a flag, not a value: give " << flag << " its value (a file named so: ./" << printable(value)
                << ")\n";
      return 2;
    }
  }
  // a configuration given to any command is read, and a bad one refused
  if (!config_path.empty()) {
    if (Status s = app::load_config(config_path, run.config); !s) {
      std::cerr << "falconry: " << s.message() << '\n';
      return 2;
    }
  }
  // NaN passes CLI11's range checks
  for (const auto& [flag, value] : {std::pair{"--duration", duration_s}, std::pair{"--rate", rate_hz}}) {
    if (std::isnan(value)) {
      std::cerr << "falconry: " << flag << " must be a number (got nan)\n";
      return 2;
    }
  }
  // what a command does not use is refused, not ignored
  auto refuse = [&](std::initializer_list<const char*> flags, const char* why) {
    for (const char* f : flags) {
      if (cli.count(f)) {
        std::cerr << "falconry: " << f << ' ' << why << '\n';
        return true;
      }
    }
    return false;
  };
  // an option that shapes another is refused when the other is not in use: it would do nothing
  auto idle = [](const CLI::App* cmd, const char* flag, bool other_in_use, const char* what_to_do) {
    if (!cmd->count(flag) || other_in_use) return false;
    std::cerr << "falconry: " << flag << " does nothing here: " << what_to_do << '\n';
    return true;
  };
  auto impairment_idle = [&](const CLI::App* cmd, const engine::Impairment& imp) {
    if (!imp.check().empty()) return false;  // a value out of range is said first, by its own check
    return idle(cmd, "--reorder-ms", imp.reorder > 0.0,
                "it is how long --reorder's packets are held back; add --reorder F (the fraction held) or drop it") ||
           idle(cmd, "--loss-burst", imp.loss > 0.0,
                "it is the mean length of a run of --loss's lost packets; add --loss F (the fraction lost) or drop it");
  };
  if (run_cmd->parsed() &&
      refuse({"--scene", "--frames", "--no-panel", "--ui-map", "--screenshot", "--headless"},
             "is not for 'run' (one Falcon and the virtual wall, in real time); drop it"))
    return 2;
  if (experiment_cmd->parsed() &&
      refuse({"--scene", "--clock", "--frames", "--no-panel", "--ui-map", "--screenshot", "--headless"},
             "is not for 'experiment' (its name is its scene; it runs headless, on simulated time with the scripted "
             "operator and on real time with a human); drop it"))
    return 2;
  if (demo_cmd->parsed() &&
      refuse({"--scene", "--clock", "--duration", "--frames", "--no-panel", "--ui-map", "--screenshot", "--headless"},
             "is not for 'demo' (each demo sets its own scene and length and runs headless); drop it"))
    return 2;
  for (const auto* cmd : {kin_cmd, params_cmd, devices_cmd}) {
    if (cmd->parsed() &&
        refuse({"--device", "--scene", "--firmware", "--serial", "--duration", "--rate", "--haptic-cpu", "--out",
                "--clock", "--spin", "--headless", "--frames", "--no-panel", "--ui-map", "--screenshot"},
               ("is not for '" + cmd->get_name() + "'; drop it").c_str()))
      return 2;
  }
  if (headless && refuse({"--ui-map", "--screenshot"}, "is for the window; a headless run writes every frame"))
    return 2;
  // a serial number names a real Falcon: 'auto' with one looks for it, and never falls back to the emulator
  if (cli.count("--serial") && run.device == "auto") run.device = "falcon";
  // what only a real-time loop or a real device uses is refused where there is none
  if (cli.count("--serial") && cli.count("--device") && run.device.rfind("emulated", 0) == 0 &&
      refuse({"--serial"}, "names a real Falcon; an emulated device has none: drop it"))
    return 2;
  // a demo on an emulated device runs on simulated time, where nothing is timed or plugged in
  if (demo_cmd->parsed() && (!cli.count("--device") || run.device.rfind("emulated", 0) == 0) &&
      refuse({"--spin", "--haptic-cpu", "--serial"},
             "is for a real device on the real clock; a demo on an emulated device runs on simulated time: drop it"))
    return 2;
  if (run.clock == "simulated" &&
      refuse({"--spin", "--haptic-cpu"}, "is for the real clock; the simulated one is not timed: drop it"))
    return 2;
  if (experiment_cmd->parsed() && experiment.operator_kind != "human" &&
      refuse({"--spin", "--haptic-cpu", "--serial"},
             "is for a real device on the real clock (--operator human); a scripted or still operator holds an "
             "emulated one on simulated time: drop it"))
    return 2;
  if (experiment_cmd->parsed() && experiment.operator_kind == "still") {
    for (const char* flag : {"--penetrations", "--same-site"}) {
      if (experiment_cmd->count(flag)) {
        std::cerr << "falconry: " << flag << " is for the scripted operator's insertions; a still hand makes none: "
                  << "drop it\n";
        return 2;
      }
    }
  }
  // the written output must reach its reader
  // (a reader that closed the pipe early, `| head`, lost the rest: said as such, with its cause)
  auto written = [](int code) {
    errno = 0;
    std::cout.flush();
    if (!std::cout) {
      std::cerr << "falconry: cannot write the output (" << (errno ? std::strerror(errno) : "the write failed")
                << ")\n";
      return code == 0 ? 2 : code;
    }
    return code;
  };

  if (demo_cmd->parsed() && demo_list) {
    bool extra = demo_cmd->count("name") || demo_cmd->count("--hand");
    for (const char* f : {"--out", "--device", "--config", "--rate", "--spin", "--haptic-cpu", "--firmware", "--serial"})
      extra = extra || cli.count(f);
    if (extra) {
      std::cerr << "falconry: demo --list takes nothing else; drop the rest, or drop --list to run one\n";
      return 2;
    }
    std::size_t wide = 0;
    for (const app::DemoInfo& d : app::demo_list()) wide = std::max(wide, d.name.size());
    for (const app::DemoInfo& d : app::demo_list())
      std::cout << d.name << std::string(wide + 2 - d.name.size(), ' ') << d.shows << '\n';
    return written(0);
  }
  if (demo_cmd->parsed() && !demo_cmd->count("name")) {
    std::cerr << "falconry: demo needs a name; the demos are:";
    for (const std::string& n : app::demo_names()) std::cerr << ' ' << n;
    std::cerr << " (falconry demo --list says what each shows)\n";
    return 2;
  }
  if (kin_cmd->parsed()) {
    app::KinModels models;
    Status s = app::load_dual_falcon(dual_path, models.dual);
    if (s) s = app::load_falcon_wrist(wrist_path, models.wrist);
    if (!s) {
      std::cerr << "falconry: " << s.message() << '\n';
      return 2;
    }
    const int bad = app::run_kin(models, std::cin, std::cout, app::interrupted);
    if (app::interrupted()) std::cerr << "falconry: kin stopped by a signal; every line read was answered\n";
    if (bad) std::cerr << "falconry: " << bad << (bad == 1 ? " line" : " lines") << " got an error answer\n";
    return written(bad ? 2 : 0);
  }
  if (devices_cmd->parsed()) return written(app::run_devices(std::cout, std::cerr));
  if (params_cmd->parsed()) return written(app::run_params(params_toml, std::cout, std::cerr));

  if (!firmware.empty()) run.config.firmware = firmware;
  if (!serial.empty()) run.config.serial = serial;
  if (duration_s > 0) run.config.duration_s = duration_s;
  if (rate_hz > 0) run.config.rate_hz = rate_hz;
  if (haptic_cpu >= -1) run.config.haptic_cpu = haptic_cpu;
  if (!out_dir.empty()) run.config.out = out_dir;
  // a CPU asked for (flag or configuration) that this machine does not give is bad input, before any device moves
  if (std::string why; run.config.haptic_cpu >= 0 && !engine::cpu_available(run.config.haptic_cpu, why)) {
    std::cerr << "falconry: " << why << " (--haptic-cpu, or [loop] haptic_cpu)\n";
    return 2;
  }
  if (run_cmd->parsed()) return written(app::run_falcon(run, std::cout, std::cerr));
  if (teleop_cmd->parsed() &&
      refuse({"--clock", "--spin", "--no-panel", "--ui-map"},
             "is not for 'teleop' (both ends run on the real clock, and the master's window as it is); drop it"))
    return 2;
  if (teleop_cmd->parsed() && teleop.role == "slave" &&
      refuse({"--frames", "--screenshot", "--firmware", "--serial"},
             "is the master's (the slave has no window and no device); drop it"))
    return 2;
  if (teleop_cmd->parsed()) {
    teleop.config = run.config;
    teleop.scene = cli.count("--scene") ? scene : "needle";
    if (cli.count("--device")) teleop.device = run.device;
    if (duration_s > 0) teleop.duration_s = duration_s;
    teleop.headless = headless;
    teleop.frames = frames;
    if (!screenshot.empty()) teleop.screenshot = screenshot;
    engine::parse_channel(teleop_channel, teleop.link.channel.kind);
    teleop.link.channel.deadline = from_seconds(1e-3 * teleop_deadline_ms);
    teleop.link.impairment.delay_s = 1e-3 * teleop_delay_ms;
    teleop.link.impairment.jitter_s = 1e-3 * teleop_jitter_ms;
    teleop.link.impairment.reorder_s = 1e-3 * teleop_reorder_ms;
    // (once the impairment is whole: a value out of range is said as such, as teleop-delay says it)
    if (impairment_idle(teleop_cmd, teleop.link.impairment) ||
        idle(teleop_cmd, "--wave-impedance", teleop.link.channel.kind == engine::ChannelKind::kWave,
             "it is the wave channel's impedance; add --channel wave or drop it"))
      return 2;
    if (teleop.role == "slave") {
      for (const char* flag : {"--device", "--headless", "--operator"}) {
        if (std::string(flag) == "--operator" ? teleop_cmd->count(flag) : cli.count(flag)) {
          std::cerr << "falconry: " << flag << " is the master's; the slave runs its scene headless, with no device: "
                    << "drop it\n";
          return 2;
        }
      }
    }
    return written(app::run_teleop(teleop, std::cout, std::cerr));
  }
  if (demo_cmd->parsed()) {
    demo.config = run.config;
    demo.hand_given = demo_cmd->count("--hand") > 0;
    if (cli.count("--device")) demo.device = run.device;
    return written(app::run_demo(demo, std::cout, std::cerr));
  }
  if (experiment_cmd->parsed() && experiment.experiment == "teleop-delay") {
    for (const char* flag : {"--operator", "--same-site"}) {
      if (experiment_cmd->count(flag)) {
        std::cerr << "falconry: " << flag << " is not for teleop-delay (a scripted operator makes each run's "
                  << "insertions, a new site each); drop it\n";
        return 2;
      }
    }
    if (duration_s > 0) {
      std::cerr << "falconry: teleop-delay's runs last as long as their --penetrations take; drop --duration\n";
      return 2;
    }
    if (experiment_cmd->count("--domain") && !teleop_delay.remote) {
      std::cerr << "falconry: --domain is for teleop-delay --remote (its slaves' DDS domain); add --remote or drop it\n";
      return 2;
    }
    teleop_delay.config = run.config;
    teleop_delay.config_file = config_path;
    {
      std::error_code ec;
      teleop_delay.program = std::filesystem::read_symlink("/proc/self/exe", ec);
      if (ec) teleop_delay.program = argv[0];
    }
    teleop_delay.session_csv = experiment.session_csv;
    if (cli.count("--device")) teleop_delay.device = run.device;
    teleop_delay.scheme = experiment.scheme.empty() ? "coupled" : experiment.scheme;
    teleop_delay.plan.penetrations = experiment_cmd->count("--penetrations") ? experiment.plan.penetrations : 2;
    teleop_delay.impairment.jitter_s = 1e-3 * jitter_ms;
    teleop_delay.impairment.reorder_s = 1e-3 * reorder_ms;
    teleop_delay.delays_ms.clear();
    for (const std::string& d : split_list(delays_text)) {
      double v = 0.0;
      if (!parse_number(d, v)) {
        std::cerr << "falconry: --delays takes numbers of milliseconds, comma-separated (got '" << d << "')\n";
        return 2;
      }
      teleop_delay.delays_ms.push_back(v);
    }
    teleop_delay.channels.clear();
    for (const std::string& c : split_list(channels_text)) {
      engine::ChannelKind k{};
      if (!engine::parse_channel(c, k)) {
        std::cerr << "falconry: --channel takes direct, tdpa and wave, comma-separated (got '" << c << "')\n";
        return 2;
      }
      teleop_delay.channels.push_back(k);
    }
    if (impairment_idle(experiment_cmd, teleop_delay.impairment) ||
        idle(experiment_cmd, "--wave-impedance",
             std::find(teleop_delay.channels.begin(), teleop_delay.channels.end(), engine::ChannelKind::kWave) !=
                     teleop_delay.channels.end() ||
                 !engine::ChannelSettings::wave_impedance_in_range(teleop_delay.channel.wave_impedance_N_s_m),
             "it is the wave channel's impedance; add wave to --channel or drop it"))
      return 2;
    return written(app::run_teleop_delay(teleop_delay, std::cout, std::cerr));
  }
  if (experiment_cmd->parsed()) {
    for (const char* flag : {"--delays", "--channel", "--jitter-ms", "--loss", "--loss-burst", "--reorder",
                             "--reorder-ms", "--wave-impedance", "--remote", "--domain"}) {
      if (experiment_cmd->count(flag)) {
        std::cerr << "falconry: " << flag << " is teleop-delay's; drop it for " << experiment.experiment << '\n';
        return 2;
      }
    }
    experiment.config = run.config;
    if (cli.count("--device")) experiment.device = run.device;
    if (duration_s > 0) {
      if (experiment.experiment == "needle") {
        std::cerr << "falconry: the needle experiment lasts as long as its --penetrations take; drop --duration\n";
        return 2;
      }
      experiment.duration_s = duration_s;
    }
    if (experiment.experiment != "needle") {
      for (const char* flag : {"--scheme", "--penetrations", "--same-site"}) {
        if (experiment_cmd->count(flag)) {
          std::cerr << "falconry: " << flag << " is the needle experiment's; drop it for " << experiment.experiment
                    << '\n';
          return 2;
        }
      }
    }
    return written(app::run_experiment(experiment, std::cout, std::cerr));
  }
  if (duration_s > 0) {
    std::cerr << "falconry: --duration is for 'run' and 'experiment ball-beam'; a headless run lasts its --frames at "
                 "30 frames/s, the window until it is closed\n";
    return 2;
  }

  // the main job: the window when there is a display, else a headless run
  if (!headless) {
    app::WindowOptions w;
    w.config = run.config;
    w.scene = scene;
    w.device = run.device;
    w.clock = run.clock;
    w.spin_us = run.spin_us;
    w.frames = frames;
    w.ui_map = ui_map;
    w.screenshot = screenshot;
    const int code = app::run_window(w, std::cout, std::cerr);
    if (code != app::kNoDisplay) return written(code);
    if (refuse({"--ui-map", "--screenshot"}, "is for the window, and there is no display (DISPLAY is not set); "
                                             "a headless run writes every frame"))
      return 2;
    std::cout << "no display: running headless (frames and data go to " << run.config.out.string() << ")\n";
  }
  // a headless run is on simulated time unless --clock real asks otherwise
  if (!cli.count("--clock") &&
      refuse({"--spin", "--haptic-cpu"}, "is for the real clock, and a headless run is on simulated time: drop it, "
                                         "or add --clock real"))
    return 2;
  app::HeadlessOptions h;
  h.config = run.config;
  h.scene = scene;
  h.device = run.device;
  if (run.clock == "real") h.clock = "simulated";  // deterministic frames unless asked otherwise
  if (cli.count("--clock")) h.clock = run.clock;
  if (frames > 0) h.frames = frames;
  h.panel = !no_panel;
  return written(app::run_headless(h, std::cout, std::cerr));
}

}  // namespace

int main(int argc, char** argv) {
  // before anything opens a device: SIGINT, SIGTERM and SIGHUP end every
  // command the same way, at zero force with whole lines on disk
  falconry::app::install_interrupt_handler();
  try {
    const int code = falconry_main(argc, argv);
    // a run refused or failed before it wrote anything leaves no folder of its own behind
    if (code != 0) falconry::app::remove_unused_output_folders();
    return code;
  } catch (const std::exception& e) {
    // every expected failure is reported where it happens; this is a bug
    std::cerr << "falconry: internal error: " << e.what() << "\nplease report it with the command you ran\n";
    return 1;
  }
}
