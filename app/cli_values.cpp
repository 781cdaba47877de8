// The option-value validators: strict parsing with one message shape for every option.
#include "app/cli_values.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <CLI/CLI.hpp>

namespace p2m::app {
namespace {

std::string refusal(const std::string& what, const std::string& expected, const std::string& value) {
  return what + "; expected " + expected + ", found '" + value + "'";
}

// What CLI11's conversion reads as the same decimal number: an optional sign, then "0" or digits
// without a leading zero (strtoll with base 0 takes "010" as octal).
bool is_decimal_integer(const std::string& v) {
  const size_t start = !v.empty() && (v[0] == '-' || v[0] == '+') ? 1 : 0;
  if (start == v.size()) return false;
  for (size_t i = start; i < v.size(); ++i)
    if (v[i] < '0' || v[i] > '9') return false;
  return v[start] != '0' || v.size() == start + 1;
}

}  // namespace

std::string list_choices(const std::vector<std::string>& choices) {
  std::string s;
  for (size_t i = 0; i < choices.size(); ++i) s += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return s;
}

CLI::Validator integer_in(long long lo, long long hi) {
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& v) {
        errno = 0;
        const long long x = is_decimal_integer(v) ? std::strtoll(v.c_str(), nullptr, 10) : 0;
        const bool ok = is_decimal_integer(v) && errno == 0 && x >= lo && x <= hi;
        return ok ? std::string() : refusal("bad value", expected, v);
      },
      "");
}

CLI::Validator number_in(double lo, double hi) {
  char range[96];
  std::snprintf(range, sizeof range, "a number in [%g, %g]", lo, hi);
  const std::string expected = range;
  return CLI::Validator(
      [=](std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        const bool ok = !v.empty() && *end == '\0' && std::isfinite(x) && x >= lo && x <= hi;
        return ok ? std::string() : refusal("bad value", expected, v);
      },
      "");
}

CLI::Validator one_of(std::vector<std::string> choices, const std::string& what) {
  const std::string expected = list_choices(choices);
  return CLI::Validator(
      [=](std::string& v) {
        for (const std::string& c : choices)
          if (v == c) return std::string();
        return refusal(what, expected, v);
      },
      "");
}

CLI::Validator valid_if(std::function<bool(const std::string&)> accepts, const std::string& expected,
                        const std::string& what) {
  return CLI::Validator([=](std::string& v) { return accepts(v) ? std::string() : refusal(what, expected, v); }, "");
}

std::optional<PixelSize> parse_pixel_size(const std::string& text, PixelSize min, int max) {
  PixelSize s;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &s.width, &s.height, &tail) != 2) return std::nullopt;
  if (s.width < min.width || s.height < min.height || s.width > max || s.height > max) return std::nullopt;
  return s;
}

CLI::Validator pixel_size(PixelSize min, int max) {
  const std::string expected = "WxH with " + std::to_string(min.width) + ".." + std::to_string(max) + " x " +
                               std::to_string(min.height) + ".." + std::to_string(max) + " pixels, e.g. 1280x720";
  return valid_if([=](const std::string& v) { return parse_pixel_size(v, min, max).has_value(); }, expected);
}

}  // namespace p2m::app
