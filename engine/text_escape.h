// Making bytes from a file safe to quote in a message: what a terminal, a log or a JSON report
// shows must be valid UTF-8 without control characters, whatever the file contained.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace p2m {

// Valid UTF-8 text passes unchanged (names in any script stay readable); every control byte
// (below 0x20 and 0x7f) and every byte that is not part of a well-formed UTF-8 sequence becomes
// `\xNN`. Idempotent: escaping an escaped string changes nothing. With `max_chars` > 0 the
// result keeps at most that many characters (never splitting a sequence) and ends in "...".
std::string escape_for_message(std::string_view bytes, std::size_t max_chars = 0);

// True when `s` is well-formed UTF-8 with no control characters: what escape_for_message makes.
bool is_printable_utf8(std::string_view s);

}  // namespace p2m
