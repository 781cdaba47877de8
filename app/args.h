// A small command-line parser: options may come before or after positional arguments.
// Each command declares which options it knows and whether they take a value.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::app {

struct OptionSpec {
  std::string name;       // "--steps"
  bool takes_value = false;
  bool repeatable = false;  // values accumulate (e.g. --source A B C or --source A --source B)
  bool multi_value = false; // consumes following non-option words too
  std::string help;
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values;  // option -> values ("" for flags)
  bool has(const std::string& o) const { return values.count(o) != 0; }
  std::string get(const std::string& o, const std::string& fallback = {}) const {
    auto it = values.find(o);
    return it == values.end() || it->second.empty() ? fallback : it->second.back();
  }
  const std::vector<std::string>& all(const std::string& o) const;
};

Result<Args> parse_args(const std::vector<std::string>& words, const std::vector<OptionSpec>& spec,
                        const std::string& command);

// Strict number parsing for option values; the message names the option.
Status parse_int_option(const Args& a, const std::string& option, int lo, int hi, int* out);
Status parse_double_option(const Args& a, const std::string& option, double lo, double hi, double* out);
// `on` or `off`; `*out` keeps its default when the option is absent.
Status parse_on_off_option(const Args& a, const std::string& option, bool* out);

}  // namespace p2m::app
