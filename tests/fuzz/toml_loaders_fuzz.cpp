// libFuzzer target for every TOML loader: the configuration, the two device
// files, each scene's settings file and each scene's gain preset. Any bytes,
// given to each loader in turn, must end in one of two ways:
//  - refused: a message that names the file, printable (no control bytes, so
//    a terminal shows what is wrong), and the loader's output untouched;
//  - accepted: every value within its bounds, every parameter the file names
//    taken exactly as written (nothing half-read, rounded or clamped), the
//    cross-checks holding, and what Falconry writes back (a preset, a scene
//    file) reading back to the same values.
// The seeds are the files Falconry ships and writes (its configuration, its
// device and scene files, a preset of each scene), put in the first corpus
// folder when the fuzzer starts.
//   cmake --build build-fuzz --target toml_loaders_fuzz
//   mkdir -p corpus && build-fuzz/tests/toml_loaders_fuzz corpus -max_total_time=60 -dict=tests/fuzz/toml.dict
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "app/config.hpp"
#include "app/device_config.hpp"
#include "app/presets.hpp"
#include "app/scene_params.hpp"
#include "scenes/registry.hpp"

namespace fs = std::filesystem;
using namespace falconry;

namespace {

void check(bool holds) {
  if (!holds) std::abort();
}

struct SceneUnderTest {
  const scenes::SceneKind* kind;
  std::unique_ptr<scenes::SceneSettings> defaults;
  std::unique_ptr<scenes::Scene> scene;  // for its live parameters, as presets hold them
};

std::vector<SceneUnderTest>& scenes_under_test() {
  static std::vector<SceneUnderTest> all = [] {
    std::vector<SceneUnderTest> v;
    for (const scenes::SceneKind& k : scenes::scene_kinds()) {
      auto d = k.defaults();
      auto s = d->make();
      v.push_back({&k, std::move(d), std::move(s)});
    }
    return v;
  }();
  return all;
}

const fs::path& input_file() {
  static const fs::path p = fs::temp_directory_path() / ("falconry-toml-fuzz-" + std::to_string(::getpid()) + ".toml");
  return p;
}
const fs::path& written_file() {
  static const fs::path p = fs::temp_directory_path() / ("falconry-toml-fuzz-" + std::to_string(::getpid()) + "-out.toml");
  return p;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  check(bool(f));
}

// a refusal names the file and can be printed as it is
void check_refusal(const Status& s) {
  const std::string& m = s.message();
  check(!m.empty());
  check(m.find(input_file().string()) != std::string::npos);
  for (unsigned char c : m) check(c >= 0x20 && c != 0x7f);
}

// the file's number or choice at `path`, when it holds one, as the loader should have read it
std::optional<double> written_value(const toml::table& file, const std::string& path, const ParamSpec& p) {
  const toml::node* n = file.at_path(path).node();
  if (!n) return std::nullopt;
  if (p.is_choice()) {
    const auto name = n->value_exact<std::string>();
    for (std::size_t i = 0; name && i < p.choices.size(); ++i)
      if (p.choices[i] == *name) return static_cast<double>(i);
    return std::nullopt;
  }
  if (n->is_integer()) return static_cast<double>(*n->value_exact<std::int64_t>());
  if (n->is_floating_point()) return *n->value_exact<double>();
  return std::nullopt;
}

// accepted: each parameter the file gives is taken as written, and within its bounds
template <class Get>
void check_taken(const std::optional<toml::table>& file, const std::string& prefix, const std::vector<ParamSpec>& specs,
                 Get get) {
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const double v = get(i);
    check(std::isfinite(v) && v >= specs[i].min && v <= specs[i].max);
    if (!file) continue;
    if (const auto w = written_value(*file, prefix + specs[i].key, specs[i])) check(*w == v);
  }
}

std::vector<double> values_of(const scenes::SceneSettings& s) {
  std::vector<double> v;
  for (std::size_t i = 0; i < s.specs().size(); ++i) v.push_back(s.get(i));
  return v;
}

std::vector<double> limit_values(const engine::ForceLimits& l) {
  std::vector<double> v;
  for (const auto& p : engine::force_limit_params()) v.push_back(p.get(l));
  return v;
}

bool same_config(const app::Config& a, const app::Config& b) {
  return a.firmware == b.firmware && a.serial == b.serial && a.serial_2 == b.serial_2 &&
         a.wrist_serial == b.wrist_serial && a.rate_hz == b.rate_hz && a.device_timeout == b.device_timeout &&
         a.haptic_cpu == b.haptic_cpu && a.duration_s == b.duration_s && a.out == b.out &&
         limit_values(a.limits) == limit_values(b.limits) && a.scene_overrides == b.scene_overrides;
}

void fuzz_config(const std::optional<toml::table>& file) {
  const app::Config before;
  app::Config c = before;
  const Status s = app::load_config(input_file(), c);
  if (!s) {
    check_refusal(s);
    check(same_config(c, before));
    return;
  }
  check(c.rate_hz >= engine::kMinRateHz && c.rate_hz <= engine::kMaxRateHz);
  check(c.device_timeout >= std::chrono::milliseconds(5) && c.device_timeout <= std::chrono::seconds(60));
  check(std::isfinite(c.duration_s) && c.duration_s > 0.0);
  const auto& limits = engine::force_limit_params();
  check_taken(file, "safety.", app::param_specs(limits), [&](std::size_t i) { return limits[i].get(c.limits); });
  // every scene then starts with what the file gave it
  for (SceneUnderTest& t : scenes_under_test()) {
    const auto settings = t.kind->defaults();
    check(bool(app::load_scene_settings(*t.kind, c, *settings)));
    check(settings->check().empty());
    check_taken(file, t.kind->name + ".", settings->specs(), [&](std::size_t i) { return settings->get(i); });
  }
}

void fuzz_scene_file(SceneUnderTest& t, const std::optional<toml::table>& file) {
  const auto settings = t.defaults->clone();
  const Status s = app::load_scene_file(input_file(), *settings);
  if (!s) {
    check_refusal(s);
    check(values_of(*settings) == values_of(*t.defaults));
    return;
  }
  check(settings->check().empty());
  check_taken(file, "", settings->specs(), [&](std::size_t i) { return settings->get(i); });
  // written back as Falconry writes a scene file, it reads back the same
  write(written_file(), app::params_toml(settings->specs(), values_of(*settings), "", true));
  const auto again = t.defaults->clone();
  check(bool(app::load_scene_file(written_file(), *again)));
  check(values_of(*again) == values_of(*settings));
}

void fuzz_preset(SceneUnderTest& t, const std::optional<toml::table>& file) {
  const scenes::ParamValues values_before = t.scene->values();
  const engine::ForceLimits limits_before{};
  scenes::ParamValues values = values_before;
  engine::ForceLimits limits = limits_before;
  const Status s = app::load_preset(input_file(), *t.scene, values, limits);
  if (!s) {
    check_refusal(s);
    check(values == values_before && limit_values(limits) == limit_values(limits_before));
    return;
  }
  const auto& params = t.scene->params();
  check_taken(file, t.kind->name + ".", params, [&](std::size_t i) { return values[i]; });
  const auto& table = engine::force_limit_params();
  check_taken(file, "safety.", app::param_specs(table), [&](std::size_t i) { return table[i].get(limits); });
  check(bool(app::save_preset(written_file(), *t.scene, values, limits)));
  scenes::ParamValues values_again = values_before;
  engine::ForceLimits limits_again = limits_before;
  check(bool(app::load_preset(written_file(), *t.scene, values_again, limits_again)));
  check(values_again == values && limit_values(limits_again) == limit_values(limits));
}

bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

void fuzz_dual_falcon() {
  const devices::DualFalconGeometry before = devices::seed_dual_falcon_geometry();
  const engine::SphericalConstraint constraint_before{};
  devices::DualFalconGeometry g = before;
  engine::SphericalConstraint c = constraint_before;
  const Status s = app::load_dual_falcon(input_file(), g, &c);
  const auto same = [](const devices::DualFalconGeometry& a, const devices::DualFalconGeometry& b) {
    bool eq = a.handle_ratio == b.handle_ratio && a.rigid_length_m == b.rigid_length_m;
    for (int i = 0; i < 2; ++i)
      eq = eq && a.falcons[i].device_R_falcon == b.falcons[i].device_R_falcon &&
           a.falcons[i].centre_m == b.falcons[i].centre_m && a.falcons[i].extension_m == b.falcons[i].extension_m;
    return eq;
  };
  if (!s) {
    check_refusal(s);
    check(same(g, before));
    check(c.centre_m == constraint_before.centre_m && c.radius_m == constraint_before.radius_m &&
          c.stiffness_N_m == constraint_before.stiffness_N_m);
    return;
  }
  check(std::isfinite(g.handle_ratio) && std::isfinite(g.rigid_length_m) && finite(c.centre_m) &&
        std::isfinite(c.radius_m) && std::isfinite(c.stiffness_N_m));
  for (const auto& f : g.falcons) {
    check(finite(f.centre_m) && finite(f.extension_m));
    // a rotation, whatever angles were written
    check((f.device_R_falcon.transpose() * f.device_R_falcon - Mat3::Identity()).norm() < 1e-9);
  }
}

void fuzz_falcon_wrist() {
  const devices::WristParams before{};
  devices::WristParams p = before;
  const Status s = app::load_falcon_wrist(input_file(), p);
  if (!s) {
    check_refusal(s);
    check(p.offset_z_m == before.offset_z_m && p.gear_ratio == before.gear_ratio &&
          p.torque_constant_Nm_A == before.torque_constant_Nm_A && p.gear_efficiency == before.gear_efficiency &&
          p.max_current_A == before.max_current_A && p.counts_per_motor_rev == before.counts_per_motor_rev &&
          p.joint_min_rad == before.joint_min_rad && p.joint_max_rad == before.joint_max_rad &&
          p.home_rad == before.home_rad);
    return;
  }
  check((p.joint_min_rad.array() < p.home_rad.array()).all() && (p.home_rad.array() < p.joint_max_rad.array()).all());
  check(std::isfinite(p.offset_z_m) && p.gear_ratio >= 1.0 && p.torque_constant_Nm_A > 0.0 &&
        p.counts_per_motor_rev >= 1.0);
}

std::string read_file(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// the shipped and written files, as seeds in the first corpus folder
void write_seeds(const fs::path& corpus) {
  std::error_code ec;
  fs::create_directories(corpus, ec);
  int n = 0;
  const auto seed = [&](const std::string& text) { write(corpus / ("seed-" + std::to_string(n++)), text); };
  seed(read_file(app::asset_path("config/falconry.toml")));
  seed(read_file(app::asset_path("devices/dual_falcon.toml")));
  seed(read_file(app::asset_path("devices/falcon_wrist.toml")));
  for (SceneUnderTest& t : scenes_under_test()) {
    seed(app::scene_file_toml(*t.kind));
    check(bool(app::save_preset(written_file(), *t.scene, t.scene->values(), engine::ForceLimits{})));
    seed(read_file(written_file()));
    // the configuration with this scene's table
    seed(read_file(app::asset_path("config/falconry.toml")) + "\n" +
         app::params_toml(t.defaults->specs(), values_of(*t.defaults), t.kind->name, false));
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  for (int i = 1; i < *argc; ++i) {
    if ((*argv)[i][0] != '-') {
      write_seeds((*argv)[i]);
      break;
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  write(input_file(), text);
  // the file as toml++ reads it, to compare what each loader took
  std::optional<toml::table> file;
  try {
    file = toml::parse(text);
  } catch (const toml::parse_error&) {
  }
  fuzz_config(file);
  fuzz_dual_falcon();
  fuzz_falcon_wrist();
  for (SceneUnderTest& t : scenes_under_test()) {
    fuzz_scene_file(t, file);
    fuzz_preset(t, file);
  }
  return 0;
}
