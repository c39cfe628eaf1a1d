// `falconry params`: every parameter table, as the documentation reads it
// (docs/parameters.md) and as a scene's settings file ships
// (assets/scenes/*.toml). Both are written from the tables, and tests check
// the shipped files are what this prints, so the docs cannot drift.
#pragma once

#include <iosfwd>
#include <string>

namespace falconry::app {

// the Markdown of every scene's table and the safety limits'
std::string params_markdown();

// `scene` empty: the Markdown; else that scene's settings file. Returns the exit code.
int run_params(const std::string& toml_scene, std::ostream& out, std::ostream& err);

}  // namespace falconry::app
