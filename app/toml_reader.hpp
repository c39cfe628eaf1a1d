// Checked reading of a TOML file: every value is looked up by its dotted path,
// checked for type and range, and the first problem becomes one message that
// names the file, the key and what is allowed. Keys that nothing reads are errors.
#pragma once

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>
#include <toml++/toml.h>

#include "core/eigen_types.hpp"
#include "core/status.hpp"
#include "core/text.hpp"

namespace falconry::app {

// the shortest decimal that reads back as v ("0.05", "6000", "2.5e-05")
std::string shortest(double v);

class TomlReader {
 public:
  // larger is not a configuration file (Falconry's own are a few kB)
  static constexpr std::uintmax_t kMaxFileBytes = 1 << 20;

  // Parses the file; status() says why when it cannot.
  explicit TomlReader(const std::filesystem::path& path);

  const Status& status() const { return status_; }
  bool ok() const { return status_.is_ok(); }

  // Each reads `path` if present (leaving `out` alone if absent) and returns ok().
  // `present`, when given, says whether the key was there
  bool number(const std::string& path, double& out, double min, double max, bool* present = nullptr);
  bool string(const std::string& path, std::string& out, bool* present = nullptr);
  bool vec3(const std::string& path, Vec3& out, double min, double max);
  // an array of exactly `count` numbers; `out` is left empty when absent
  bool numbers(const std::string& path, std::vector<double>& out, std::size_t count, double min, double max);
  // a problem the caller found in what was read: the first one is kept
  bool refuse(const std::string& message) { return fail(message); }
  // a table at `path` ("ball-beam", "ball-beam.feel")
  bool has_table(const std::string& path) const;
  const std::string& file() const { return file_; }
  // the file's top-level keys and tables
  std::vector<std::string> root_keys() const;
  // the tables of the paths read so far ("loop" of "loop.rate_hz")
  std::set<std::string> tables_read() const;
  // after the reads: every key in the file must be one of the paths read
  // (so a misspelt key is an error, not a setting silently ignored)
  bool only_asked();
  // whether a key under `table` was read (an empty table is known by where it leads)
  bool leads_to_asked(const std::string& table) const;

 private:
  bool fail(const std::string& message);
  // a number node as a double, exactly, or a failure that says why
  bool value_of(const toml::node& n, const std::string& path, double& out);
  const toml::node* node(const std::string& path);  // and remembers that it was asked for

  std::string file_;
  toml::table root_;
  Status status_;
  std::set<std::string> asked_;
};

}  // namespace falconry::app
