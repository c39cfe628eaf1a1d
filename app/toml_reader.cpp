#include "app/toml_reader.hpp"

#include <cmath>

namespace falconry::app {

TomlReader::TomlReader(const std::filesystem::path& path) : file_(path.string()) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    status_ = Status::error("configuration file '" + file_ + "' does not exist");
    return;
  }
  try {
    root_ = toml::parse_file(file_);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    status_ = Status::error("configuration '" + file_ + "', line " + std::to_string(where.line) + ", column " +
                            std::to_string(where.column) + ": " + std::string(e.description()));
  }
}

bool TomlReader::fail(const std::string& message) {
  if (status_) status_ = Status::error("configuration '" + file_ + "': " + message);
  return false;
}

const toml::node* TomlReader::node(const std::string& path) {
  asked_.insert(path);
  return root_.at_path(path).node();
}

bool TomlReader::number(const std::string& path, double& out, double min, double max) {
  if (!ok()) return false;
  const toml::node* n = node(path);
  if (!n) return true;
  if (!(n->is_integer() || n->is_floating_point())) return fail(path + " must be a number");
  const double v = *n->value<double>();
  if (!std::isfinite(v) || v < min || v > max) {
    return fail(path + " = " + std::to_string(v) + " is outside " + std::to_string(min) + " .. " +
                std::to_string(max));
  }
  out = v;
  return true;
}

bool TomlReader::string(const std::string& path, std::string& out) {
  if (!ok()) return false;
  const toml::node* n = node(path);
  if (!n) return true;
  if (!n->is_string()) return fail(path + " must be a string");
  out = *n->value<std::string>();
  return true;
}

bool TomlReader::numbers(const std::string& path, std::vector<double>& out, std::size_t count, double min,
                         double max) {
  out.clear();
  if (!ok()) return false;
  const toml::node* n = node(path);
  if (!n) return true;
  const toml::array* a = n->as_array();
  const std::string shape = path + " must be an array of " + std::to_string(count) + " numbers";
  if (!a || a->size() != count) return fail(shape);
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) {
    const toml::node& e = (*a)[i];
    if (!(e.is_integer() || e.is_floating_point())) return fail(shape);
    v[i] = *e.value<double>();
    if (!std::isfinite(v[i]) || v[i] < min || v[i] > max) {
      return fail(path + " has " + std::to_string(v[i]) + ", outside " + std::to_string(min) + " .. " +
                  std::to_string(max));
    }
  }
  out = v;
  return true;
}

bool TomlReader::vec3(const std::string& path, Vec3& out, double min, double max) {
  std::vector<double> v;
  if (!numbers(path, v, 3, min, max)) return false;
  if (!v.empty()) out = Vec3(v[0], v[1], v[2]);
  return true;
}

bool TomlReader::only_asked() {
  if (!ok()) return false;
  const std::set<std::string>& known = asked_;
  for (const auto& [key, value] : root_) {
    const std::string name(key.str());
    if (const toml::table* t = value.as_table()) {
      for (const auto& [sub, v] : *t) {
        const std::string full = name + "." + std::string(sub.str());
        if (!known.count(full)) return fail("unknown key '" + full + "'");
      }
    } else if (!known.count(name)) {
      return fail("unknown key '" + name + "'");
    }
  }
  return true;
}

}  // namespace falconry::app
