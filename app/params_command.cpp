#include "app/params_command.hpp"

#include <ostream>
#include <sstream>

#include "app/scene_params.hpp"
#include "engine/safety.hpp"
#include "scenes/registry.hpp"

namespace falconry::app {

namespace {

// a table cell: a | in the text escaped, as Markdown tables read it (|B| stays |B|)
std::string cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string shown(const ParamSpec& p, double v) {
  if (p.is_choice()) return "`" + p.choices[static_cast<std::size_t>(p.clamp(v))] + "`";
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string bounds(const ParamSpec& p, bool upper) {
  if (p.is_choice()) {
    std::string s;
    for (const std::string& c : p.choices) s += (s.empty() ? "" : ", ") + ("`" + c + "`");
    return upper ? "" : s;
  }
  std::ostringstream o;
  o << (upper ? p.max : p.min);
  return o.str();
}

void table(std::ostream& out, const std::vector<ParamSpec>& specs, const std::vector<double>& values) {
  out << "| key | what | unit | from | to | default | when | where the default comes from |\n"
         "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ParamSpec& p = specs[i];
    out << "| `" << p.key << "` | " << cell(p.label) << " | " << cell(p.unit) << " | " << bounds(p, false) << " | "
        << bounds(p, true) << " | " << shown(p, values[i]) << " | " << (p.use == Use::live ? "live" : "setup") << " | "
        << cell(origin_text(p)) << " |\n";
  }
}

}  // namespace

std::string params_markdown() {
  std::ostringstream out;
  out << "# Parameters\n\n"
         "Every setting of every scene, and the safety limits, each declared once in a table in the code; this\n"
         "page, each scene's settings file (`assets/scenes/*.toml`), the configuration's checks, presets, the\n"
         "panel and the CSV's column names are all read from those tables. This page is what `falconry params`\n"
         "prints, and a test checks that it still is.\n\n"
         "*live* parameters are in the panel and in presets and change while the scene runs (the haptic thread\n"
         "takes a whole set between ticks); *setup* ones are read when the scene is built. *seed* values are the\n"
         "papers'; *chosen* ones are Falconry's, with the reason.\n";
  for (const scenes::SceneKind& kind : scenes::scene_kinds()) {
    const auto settings = kind.defaults();
    std::vector<double> values;
    for (std::size_t i = 0; i < settings->specs().size(); ++i) values.push_back(settings->get(i));
    out << "\n## `" << kind.name << "`: " << kind.title << "\n\n"
        << kind.summary << ". Its settings file is `assets/" << kind.file
        << "`; a configuration file overrides any key in a `[" << kind.name << "]` table.\n\n";
    table(out, settings->specs(), values);
  }
  const engine::ForceLimits limits;
  std::vector<double> values;
  for (const auto& p : engine::force_limit_params()) values.push_back(p.get(limits));
  out << "\n## Safety limits\n\nIn the configuration's `[safety]` table, in presets and in the panel; every device, "
         "every scene.\n\n";
  table(out, param_specs(engine::force_limit_params()), values);
  return out.str();
}

int run_params(const std::string& toml_scene, std::ostream& out, std::ostream& err) {
  if (toml_scene.empty()) {
    out << params_markdown();
    return 0;
  }
  const scenes::SceneKind* kind = scenes::find_scene(toml_scene);
  if (!kind) {
    err << "falconry: unknown scene '" << toml_scene << "'; the scenes are:";
    for (const std::string& n : scenes::scene_names()) err << ' ' << n;
    err << '\n';
    return 2;
  }
  out << scene_file_toml(*kind);
  return 0;
}

}  // namespace falconry::app
