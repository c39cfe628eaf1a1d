// Parameters, each declared once in a table over a settings struct: its key,
// label, unit, bounds, where its value comes from, and the field it sets. A
// scene's gains and the safety limits are such tables; the settings files,
// the user's configuration, presets, the panel, apply() on the haptic thread,
// the CSV's column names and docs/parameters.md all read them, so they cannot
// disagree. A default is the field's own initialiser in its struct: it is
// written nowhere else.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace falconry {

// where a default comes from
enum class Origin : std::uint8_t {
  seed,    // one of the two papers gives it (the note says where)
  chosen,  // Falconry's choice (the note says why)
};

// when a parameter takes effect
enum class Use : std::uint8_t {
  live,   // while running: the panel and presets change it, the haptic thread applies it between ticks
  setup,  // when the scene is built: from its settings file and the configuration only
};

struct ParamSpec {
  std::string key;    // the path in the scene's settings file: "feel.torque_gain"
  std::string label;  // in full, for the panel: "torque display gain"
  std::string unit;   // "N m/rad"; empty for a plain number
  double min = 0.0;
  double max = 1.0;
  Origin origin = Origin::chosen;
  std::string note;  // the seed's equation or table, or why the value was chosen
  Use use = Use::live;
  // a named choice (TOML takes the name, the panel a list): the value is the name's index
  std::vector<std::string> choices{};

  bool is_choice() const { return !choices.empty(); }
  // the label with its unit, as the panel shows it
  std::string titled() const { return unit.empty() ? label : label + " [" + unit + "]"; }
  // v within the bounds (a choice: the nearest index)
  double clamp(double v) const {
    if (!(v >= min)) v = min;  // NaN goes to the minimum
    if (v > max) v = max;
    return is_choice() ? std::round(v) : v;
  }
};

// a spec and how to read and write its field in a settings struct `Config`
template <class Config>
struct Param {
  ParamSpec spec;
  double (*get)(const Config&);
  void (*set)(Config&, double);
};

// the value of a field of any arithmetic or enum type, as a double, and back
template <class T>
double field_value(const T& v) {
  if constexpr (std::is_enum_v<T>) return static_cast<double>(static_cast<std::underlying_type_t<T>>(v));
  else return static_cast<double>(v);
}
template <class T>
void set_field(T& field, double v) {
  if constexpr (std::is_enum_v<T>) field = static_cast<T>(static_cast<std::underlying_type_t<T>>(std::lround(v)));
  else if constexpr (std::is_integral_v<T>) field = static_cast<T>(std::lround(v));
  else field = static_cast<T>(v);
}

}  // namespace falconry

// The accessor pair of a Param: FALCONRY_FIELD(BallBeamConfig, torque_gain),
// or a nested member: FALCONRY_FIELD(NeedleConfig, admittance.stiffness.force).
#define FALCONRY_FIELD(Config, member)                                               \
  [](const Config& c) { return ::falconry::field_value(c.member); },       \
      [](Config& c, double v) { ::falconry::set_field(c.member, v); }
