#include "app/scene_params.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <sstream>

#include "app/device_config.hpp"
#include "app/toml_reader.hpp"

namespace falconry::app {

namespace {

std::string choices_text(const ParamSpec& p) {
  std::string s;
  for (std::size_t i = 0; i < p.choices.size(); ++i) s += (i ? i + 1 == p.choices.size() ? " or \"" : ", \"" : "\"") + p.choices[i] + "\"";
  return s;
}

// the shortest decimal that reads back as v, written as a TOML float
std::string number_text(double v) {
  std::string s = shortest(v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // inf and nan never get here: bounds are finite
  return s;
}

std::string section_of(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string name_of(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// a long line cut at spaces into lines of at most `width`, each begun with `lead`
std::string wrapped(const std::string& text, const std::string& lead, std::size_t width) {
  std::string out, line;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (!line.empty() && lead.size() + line.size() + 1 + word.size() > width) {
      out += lead + line + '\n';
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += lead + line + '\n';
  return out;
}

}  // namespace

std::string origin_text(const ParamSpec& p) {
  std::string s = p.origin == Origin::seed ? p.note : p.note.empty() ? "chosen" : "chosen: " + p.note;
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  if (!s.empty() && s.back() != '.') s += '.';
  return s;
}

ParamReadings read_params(TomlReader& r, const std::string& prefix, const std::vector<ParamSpec>& specs,
                          bool live_only) {
  ParamReadings read;
  for (std::size_t i = 0; i < specs.size() && r.ok(); ++i) {
    const ParamSpec& p = specs[i];
    if (live_only && p.use != Use::live) continue;
    const std::string path = prefix + p.key;
    if (p.is_choice()) {
      std::string name;
      bool present = false;
      if (!r.string(path, name, &present) || !present) continue;
      const auto it = std::find(p.choices.begin(), p.choices.end(), name);
      if (it == p.choices.end()) {
        r.refuse(path + " must be " + choices_text(p) + " (got \"" + printable(name) + "\")");
        continue;
      }
      read.emplace_back(i, static_cast<double>(it - p.choices.begin()));
      continue;
    }
    double v = 0.0;
    bool present = false;
    if (r.number(path, v, p.min, p.max, &present) && present) read.emplace_back(i, v);
  }
  return read;
}

std::filesystem::path scene_file(const scenes::SceneKind& kind) { return asset_path(kind.file); }

Status load_scene_file(const std::filesystem::path& path, scenes::SceneSettings& settings) {
  TomlReader r(path);
  if (!r.ok()) return r.status();
  const ParamReadings read = read_params(r, "", settings.specs(), false);
  r.only_asked();
  if (!r.ok()) return r.status();
  std::unique_ptr<scenes::SceneSettings> next = settings.clone();
  for (const auto& [i, v] : read) next->set(i, v);
  if (const std::string why = next->check(); !why.empty())
    return Status::error("configuration '" + path.string() + "': " + why);
  for (const auto& [i, v] : read) settings.set(i, v);
  return Status::ok();
}

std::string params_toml(const std::vector<ParamSpec>& specs, const std::vector<double>& values,
                        const std::string& within, bool comments) {
  std::ostringstream out;
  // the sections in the order their first key comes
  std::vector<std::string> sections;
  for (const ParamSpec& p : specs) {
    const std::string s = section_of(p.key);
    if (std::find(sections.begin(), sections.end(), s) == sections.end()) sections.push_back(s);
  }
  bool first = true;
  for (const std::string& section : sections) {
    const std::string table = within.empty() ? section : section.empty() ? within : within + "." + section;
    if (!table.empty()) out << (first ? "" : "\n") << '[' << table << "]\n";
    first = false;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const ParamSpec& p = specs[i];
      if (section_of(p.key) != section) continue;
      if (comments) {
        std::string text = p.titled() + ": " +
                           (p.is_choice() ? choices_text(p) : number_text(p.min) + " to " + number_text(p.max)) +
                           (p.use == Use::live ? ", in the panel. " : ". ") + origin_text(p);
        out << wrapped(text, "# ", 100);
      }
      out << name_of(p.key) << " = ";
      if (p.is_choice()) out << '"' << p.choices[static_cast<std::size_t>(p.clamp(values[i]))] << '"';
      else out << number_text(values[i]);
      out << '\n';
    }
  }
  return out.str();
}

std::string scene_file_toml(const scenes::SceneKind& kind) {
  const auto settings = kind.defaults();
  std::vector<double> values;
  for (std::size_t i = 0; i < settings->specs().size(); ++i) values.push_back(settings->get(i));
  return "# The " + kind.title + " scene's settings: every key is optional and the values here are the\n"
         "# defaults. Written by 'falconry params --toml " + kind.name + "' from the scene's parameter table;\n"
         "# a configuration file overrides any of them under [" + kind.name + "], with the same sections\n"
         "# (a key of [feel] here is one of [" + kind.name + ".feel] there).\n\n" +
         params_toml(settings->specs(), values, "", true);
}

}  // namespace falconry::app
