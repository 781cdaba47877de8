// escape_for_message: valid UTF-8 untouched, control and invalid bytes as \xNN, idempotent.
#include <doctest/doctest.h>

#include <string>

#include "engine/text_escape.h"

using p2m::escape_for_message;
using p2m::is_printable_utf8;

TEST_CASE("valid UTF-8 passes unchanged, in any script") {
  const std::string s = "Hüfte 腰 bone_01";
  CHECK(escape_for_message(s) == s);
  CHECK(is_printable_utf8(s));
}

TEST_CASE("control bytes and invalid sequences become \\xNN") {
  CHECK(escape_for_message(std::string("a\nb\x07")) == "a\\x0Ab\\x07");
  CHECK(escape_for_message("\xff") == "\\xFF");
  CHECK(escape_for_message("\xc3") == "\\xC3");                   // truncated sequence
  CHECK(escape_for_message("\xc0\xaf") == "\\xC0\\xAF");          // overlong '/'
  CHECK(escape_for_message("\xed\xa0\x80") == "\\xED\\xA0\\x80");  // a UTF-16 surrogate
  CHECK(escape_for_message("\xf4\x90\x80\x80") == "\\xF4\\x90\\x80\\x80");  // above U+10FFFF
  CHECK(is_printable_utf8(escape_for_message("\x01\xff\xc3(")));
}

TEST_CASE("escaping is idempotent and truncation never splits a character") {
  const std::string once = escape_for_message("x\x01\xfe");
  CHECK(escape_for_message(once) == once);
  CHECK(escape_for_message("ééé", 2) == "éé...");
  CHECK(escape_for_message("ab", 2) == "ab");
}
