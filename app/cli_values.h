// Validators for option values (CLI11): each refuses a value with the project's message,
// `bad value; expected X, found 'V'`, which CLI11 prefixes with the option's name.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class Validator;
}

namespace p2m::app {

// A decimal integer in [lo, hi]. Leading zeros and "0x" are refused, since CLI11 would convert
// them as octal or hexadecimal.
CLI::Validator integer_in(long long lo, long long hi);
// A finite number in [lo, hi].
CLI::Validator number_in(double lo, double hi);
// One of `choices`; `what` opens the message ("unknown variant; expected p2m, ... found 'x'").
CLI::Validator one_of(std::vector<std::string> choices, const std::string& what = "bad value");
// Values `accepts` takes; `expected` says what they look like ("WxH, e.g. 1280x720").
CLI::Validator valid_if(std::function<bool(const std::string&)> accepts, const std::string& expected,
                        const std::string& what = "bad value");

// "a, b or c": how messages and help list choices.
std::string list_choices(const std::vector<std::string>& choices);

struct PixelSize {
  int width = 0, height = 0;
};
// "WxH" with each side in [min, max] pixels; nothing for any other text.
std::optional<PixelSize> parse_pixel_size(const std::string& text, PixelSize min, int max);
// The validator of parse_pixel_size's values.
CLI::Validator pixel_size(PixelSize min, int max);

}  // namespace p2m::app
