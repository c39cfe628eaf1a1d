// Text from outside (a file, the command line, the wire) made fit to quote in
// a message.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace falconry {

// each control character (C0, DEL, C1, a bidirectional override) as the escape that writes it in TOML and JSON (a NUL
// as \u0000, an escape as \u001B), so a terminal shows it instead of obeying
// it, and a byte that is not UTF-8 as \xFF; past 200 bytes the rest is
// counted, not shown
std::string printable(std::string_view text);

// whether `text` holds a control character, C0, DEL, UTF-8's C1 or a
// bidirectional override or isolate (a path or a serial number with one is refused)
bool has_control_character(std::string_view text);

// "0, 5,20" as {"0", "5", "20"}: split at commas, each item's spaces trimmed
// (an empty item is kept, empty, for the caller to refuse)
std::vector<std::string> split_list(std::string_view text);
// the whole of `text` as a finite decimal number (spaces around it allowed;
// no hex, inf or nan); false otherwise
bool parse_number(std::string_view text, double& value);

}  // namespace falconry
