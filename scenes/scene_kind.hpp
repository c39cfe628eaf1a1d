// What the registry knows of each scene: its name, its settings (through its
// parameter table), how to build it, its scripted player and the columns of
// its view. Nothing outside a scene's folder needs its types.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "devices/emulation/operator_hand.hpp"
#include "engine/snapshot.hpp"
#include "core/param_table.hpp"
#include "scenes/scene.hpp"

namespace falconry::scenes {

// One scene's settings, read and written through its parameter table.
class SceneSettings {
 public:
  virtual ~SceneSettings() = default;
  // every parameter, live and setup, in the table's order
  virtual const std::vector<ParamSpec>& specs() const = 0;
  virtual double get(std::size_t i) const = 0;
  // within the parameter's bounds
  virtual void set(std::size_t i, double value) = 0;
  // what no single bound can say (the arm reaches the phantom, the plate
  // clears the floor): empty when the settings are sound
  virtual std::string check() const = 0;
  virtual std::unique_ptr<Scene> make() const = 0;
  virtual std::unique_ptr<SceneSettings> clone() const = 0;

  std::optional<std::size_t> find(std::string_view key) const {
    for (std::size_t i = 0; i < specs().size(); ++i)
      if (specs()[i].key == key) return i;
    return std::nullopt;
  }
};

// The settings of a scene type `SceneT` built from a `Config`.
template <class Config, class SceneT>
class TypedSettings final : public SceneSettings {
 public:
  using Check = std::string (*)(const Config&);
  TypedSettings(const std::vector<Param<Config>>& table, Check cross_check = nullptr, const Config& initial = Config{})
      : config(initial), table_(table), check_(cross_check) {
    for (const Param<Config>& p : table) specs_.push_back(p.spec);
  }
  const std::vector<ParamSpec>& specs() const override { return specs_; }
  double get(std::size_t i) const override { return table_[i].get(config); }
  void set(std::size_t i, double value) override { table_[i].set(config, specs_[i].clamp(value)); }
  std::string check() const override { return check_ ? check_(config) : std::string(); }
  std::unique_ptr<Scene> make() const override { return std::make_unique<SceneT>(config); }
  std::unique_ptr<SceneSettings> clone() const override { return std::make_unique<TypedSettings>(*this); }

  Config config;

 private:
  const std::vector<Param<Config>>& table_;
  Check check_;
  std::vector<ParamSpec> specs_;
};

// A view's member as a CSV column, and a 3-vector member as three (x, y, z).
template <class View, class T>
engine::SnapshotField view_column(const std::string& name, T View::*member) {
  return {name, [member](const engine::HapticSnapshot& s) { return static_cast<double>(engine::read_view_member(s, member)); }};
}
template <class View>
void add_view_columns(std::vector<engine::SnapshotField>& out, const std::string& prefix, const std::string& unit,
                      std::array<double, 3> View::*member) {
  const char* axis[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i)
    out.push_back({prefix + axis[i] + unit,
                   [member, i](const engine::HapticSnapshot& s) { return engine::read_view_member(s, member)[i]; }});
}

struct SceneKind {
  std::string name;     // on the command line: "ball-beam"
  std::string title;    // "ball and beam"
  std::string summary;  // a line on what it is, for the docs
  std::string file;     // its settings file under assets/ ("scenes/ball_beam.toml")
  std::function<std::unique_ptr<SceneSettings>()> defaults;
  // the scripted operator of headless runs (it runs on the haptic thread, as the scene does)
  std::function<devices::PoseTrajectory(Scene&)> player;
  // the CSV columns of the scene's view
  std::vector<engine::SnapshotField> view_fields;
};

}  // namespace falconry::scenes
