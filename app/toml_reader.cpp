#include "app/toml_reader.hpp"

#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

namespace falconry::app {

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

// The first key or table name of more than kMaxKeyParts dotted parts, as
// "line N: ...", or empty. toml++ reads each part a level deeper, and some
// ten thousand of them (80 kB, under the size cap) overflow the stack; every
// key of Falconry's has at most four. (A line's dots are counted up to its
// '=', '#' or ']'; the numbers of an array run on over lines have no '=' and
// are let through whole by the 64.)
constexpr int kMaxKeyParts = 64;
std::string too_deep(const std::string& text) {
  int line = 1;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    // the key part: a [table] header, or what comes before the first '=' (quotes skipped)
    int dots = 0;
    char quote = 0;
    for (std::size_t i = at; i < end; ++i) {
      const char c = text[i];
      if (quote) {
        if (c == '\\' && quote == '"') ++i;
        else if (c == quote) quote = 0;
        continue;
      }
      if (c == '"' || c == '\'') quote = c;
      else if (c == '#' || c == '=' || c == ']') break;
      else if (c == '.') ++dots;
    }
    if (dots >= kMaxKeyParts)
      return "line " + std::to_string(line) + ": a key of " + std::to_string(dots + 1) +
             " dotted parts (at most " + std::to_string(kMaxKeyParts) + "; Falconry's keys have one to four)";
    at = end + 1;
    ++line;
  }
  return {};
}

}  // namespace

TomlReader::TomlReader(const std::filesystem::path& path) : file_(path.string()) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found) {
    status_ = Status::error("configuration file '" + file_ + "' does not exist");
    return;
  }
  if (ec) {  // a loop of links, a name too long, a folder that cannot be searched
    status_ = Status::error("configuration file '" + file_ + "' cannot be reached: " + ec.message());
    return;
  }
  // a folder, a device or a pipe is not a configuration file (it would read as empty)
  if (st.type() != std::filesystem::file_type::regular) {
    status_ = Status::error("configuration '" + file_ + "' is not a file: give the path of a TOML file");
    return;
  }
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxFileBytes) {
    status_ = Status::error("configuration '" + file_ + "' is " + std::to_string(size) +
                            " bytes: a configuration file is at most " + std::to_string(kMaxFileBytes) + " bytes");
    return;
  }
  if (std::ifstream probe(path); !probe) {
    status_ = Status::error("configuration file '" + file_ + "' cannot be read: " + std::strerror(errno));
    return;
  }
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (const std::string why = too_deep(text); !why.empty()) {
    status_ = Status::error("configuration '" + file_ + "', " + why);
    return;
  }
  try {
    root_ = toml::parse(text, file_);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    status_ = Status::error("configuration '" + file_ + "', line " + std::to_string(where.line) + ", column " +
                            std::to_string(where.column) + ": " + printable(e.description()));
  }
}

bool TomlReader::fail(const std::string& message) {
  if (status_) status_ = Status::error("configuration '" + file_ + "': " + message);
  return false;
}

bool TomlReader::value_of(const toml::node& n, const std::string& path, double& out) {
  // an integer is read as one, and must be one a double holds exactly (toml++
  // gives no double for an integer beyond 2^53)
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  if (const auto i = n.value_exact<std::int64_t>(); i && n.is_integer()) {
    if (*i > kExact || *i < -kExact) return fail(path + " = " + std::to_string(*i) + " is too large to be exact");
    out = static_cast<double>(*i);
    return true;
  }
  if (const auto d = n.value_exact<double>(); d && n.is_floating_point()) {
    out = *d;
    return true;
  }
  return fail(path + " must be a number");
}

const toml::node* TomlReader::node(const std::string& path) {
  asked_.insert(path);
  return root_.at_path(path).node();
}

bool TomlReader::number(const std::string& path, double& out, double min, double max, bool* present) {
  if (present) *present = false;
  if (!ok()) return false;
  const toml::node* n = node(path);
  if (!n) return true;
  if (present) *present = true;
  double v = 0.0;
  if (!value_of(*n, path, v)) return false;
  if (!std::isfinite(v) || v < min || v > max) {
    return fail(path + " = " + shortest(v) + " is outside " + shortest(min) + " to " + shortest(max));
  }
  out = v;
  return true;
}

bool TomlReader::string(const std::string& path, std::string& out, bool* present) {
  if (present) *present = false;
  if (!ok()) return false;
  const toml::node* n = node(path);
  if (!n) return true;
  if (present) *present = true;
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
    if (!value_of(e, path, v[i])) return false;
    if (!std::isfinite(v[i]) || v[i] < min || v[i] > max) {
      return fail(path + " has " + shortest(v[i]) + ", outside " + shortest(min) + " to " + shortest(max));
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

std::vector<std::string> TomlReader::root_keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, value] : root_) keys.emplace_back(key.str());
  return keys;
}

std::set<std::string> TomlReader::tables_read() const {
  std::set<std::string> tables;
  for (const std::string& path : asked_)
    if (const auto dot = path.find('.'); dot != std::string::npos) tables.insert(path.substr(0, dot));
  return tables;
}

bool TomlReader::has_table(const std::string& path) const {
  const toml::node* n = root_.at_path(path).node();
  return n && n->is_table();
}

bool TomlReader::leads_to_asked(const std::string& table) const {
  const std::string prefix = table + ".";
  const auto it = asked_.lower_bound(prefix);
  return it != asked_.end() && it->compare(0, prefix.size(), prefix) == 0;
}

bool TomlReader::only_asked() {
  if (!ok()) return false;
  // every value at any depth must be a key that was read (a table is its keys)
  std::string unknown;
  auto walk = [&](auto&& self, const toml::table& t, const std::string& prefix) -> void {
    for (const auto& [key, value] : t) {
      if (!unknown.empty()) return;
      const std::string full = prefix + std::string(key.str());
      // a quoted key with a dot in it ("safety.max_force_N" = 2) reads like a
      // path but is not one: nothing reads it
      if (key.str().find('.') != std::string_view::npos) unknown = full;
      else if (const toml::table* sub = value.as_table()) {
        // an empty table has no key to find unknown: its name must lead to a key that was read
        if (sub->empty() && !leads_to_asked(full)) unknown = full;
        else self(self, *sub, full + ".");
      } else if (!asked_.count(full)) unknown = full;
    }
  };
  walk(walk, root_, "");
  if (!unknown.empty())
    return fail("unknown key '" + printable(unknown) + "' ('falconry params' lists the scenes' keys, "
                "assets/config/falconry.toml the rest)");
  return true;
}

}  // namespace falconry::app
