#include "core/text.hpp"

#include <cstdio>

namespace falconry {

std::string printable(std::string_view text) {
  // a key or a name of a few hundred bytes says what it is; the rest is counted
  constexpr std::size_t kShown = 200;
  const std::size_t cut = text.size() > kShown ? text.size() - kShown : 0;
  if (cut) text = text.substr(0, kShown);
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
      continue;
    }
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\u%04X", u);
    out += buf;
  }
  if (cut) out += "... (" + std::to_string(cut) + " bytes more)";
  return out;
}

bool has_control_character(std::string_view text) {
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return true;
  }
  return false;
}

}  // namespace falconry
