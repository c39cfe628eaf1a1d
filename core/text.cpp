#include "core/text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>

namespace falconry {

namespace {

// the C1 control character (U+0080 to U+009F) whose UTF-8 (C2 80 to C2 9F)
// starts at text[i], or 0: a terminal obeys U+009B as it obeys ESC [
unsigned c1_control(std::string_view text, std::size_t i) {
  if (i + 1 >= text.size() || static_cast<unsigned char>(text[i]) != 0xc2) return 0;
  const auto next = static_cast<unsigned char>(text[i + 1]);
  return next >= 0x80 && next <= 0x9f ? next : 0;
}

// the bidirectional override or isolate (U+202A to U+202E, U+2066 to U+2069)
// whose UTF-8 starts at text[i], or 0: it turns the rest of a terminal's line
// around, so "serial ab<RLO>c" shows as another serial
unsigned bidi_control(std::string_view text, std::size_t i) {
  if (i + 2 >= text.size() || static_cast<unsigned char>(text[i]) != 0xe2) return 0;
  const auto b1 = static_cast<unsigned char>(text[i + 1]), b2 = static_cast<unsigned char>(text[i + 2]);
  if (b1 == 0x80 && b2 >= 0xaa && b2 <= 0xae) return 0x202au + (b2 - 0xaau);
  if (b1 == 0x81 && b2 >= 0xa6 && b2 <= 0xa9) return 0x2066u + (b2 - 0xa6u);
  return 0;
}

// the length of the well-formed UTF-8 sequence at text[i] (1 for ASCII), or 0
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned lead = b(i);
  if (lead < 0x80) return 1;
  // C2..DF: 2 bytes; E0..EF: 3; F0..F4: 4 (C0, C1 and F5 up are never UTF-8)
  const std::size_t n = lead >= 0xc2 && lead <= 0xdf ? 2 : lead >= 0xe0 && lead <= 0xef ? 3
                        : lead >= 0xf0 && lead <= 0xf4 ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((b(i + k) & 0xc0) != 0x80) return 0;
  // no overlong three- or four-byte forms, no surrogates, nothing past U+10FFFF
  if ((lead == 0xe0 && b(i + 1) < 0xa0) || (lead == 0xed && b(i + 1) >= 0xa0) || (lead == 0xf0 && b(i + 1) < 0x90) ||
      (lead == 0xf4 && b(i + 1) >= 0x90))
    return 0;
  return n;
}

}  // namespace

std::string printable(std::string_view text) {
  // a key or a name of a few hundred bytes says what it is; the rest is counted
  constexpr std::size_t kShown = 200;
  const std::size_t cut = text.size() > kShown ? text.size() - kShown : 0;
  if (cut) text = text.substr(0, kShown);
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned u = static_cast<unsigned char>(text[i]);
    char buf[16];  // "\\u" and up to eight hex digits (an unsigned, as -Wformat-truncation counts)
    if (const unsigned c1 = c1_control(text, i)) {
      std::snprintf(buf, sizeof buf, "\\u%04X", c1);
      ++i;
    } else if (const unsigned bidi = bidi_control(text, i)) {
      std::snprintf(buf, sizeof buf, "\\u%04X", bidi);
      i += 2;
    } else if (u < 0x20 || u == 0x7f) {
      std::snprintf(buf, sizeof buf, "\\u%04X", u);
    } else if (const std::size_t n = utf8_length(text, i); n == 0) {
      // a byte that is not UTF-8 (a terminal would show a replacement mark)
      std::snprintf(buf, sizeof buf, "\\x%02X", u);
    } else {
      out.append(text.substr(i, n));
      i += n - 1;
      continue;
    }
    out += buf;
  }
  if (cut) out += "... (" + std::to_string(cut) + " bytes more)";
  return out;
}

bool has_control_character(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto u = static_cast<unsigned char>(text[i]);
    if (u < 0x20 || u == 0x7f || c1_control(text, i) || bidi_control(text, i)) return true;
  }
  return false;
}

std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string_view item = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    items.emplace_back(item);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return items;
}

bool parse_number(std::string_view text, double& value) {
  // decimal only: strtod would also read hex (0x10), inf and nan
  if (text.find_first_of("xXiInN") != std::string_view::npos) return false;
  const std::string s(text);
  const char* begin = s.c_str();
  while (*begin == ' ' || *begin == '\t') ++begin;
  if (*begin == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  while (*end == ' ' || *end == '\t') ++end;
  if (*end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  value = v;
  return true;
}

}  // namespace falconry
