// Command-line parsing shared by every p2m command.
#include "app/args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace p2m::app {

const std::vector<std::string>& Args::all(const std::string& o) const {
  static const std::vector<std::string> kEmpty;
  auto it = values.find(o);
  return it == values.end() ? kEmpty : it->second;
}

Result<Args> parse_args(const std::vector<std::string>& words, const std::vector<OptionSpec>& spec,
                        const std::string& command) {
  Args a;
  bool options_done = false;
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (options_done || w.size() < 2 || w[0] != '-' || (w[1] != '-' && w.size() > 1 && std::isdigit(static_cast<unsigned char>(w[1])))) {
      a.positional.push_back(w);
      continue;
    }
    if (w == "--") {
      options_done = true;
      continue;
    }
    std::string name = w, inline_value;
    bool has_inline = false;
    if (auto eq = w.find('='); eq != std::string::npos) {
      name = w.substr(0, eq);
      inline_value = w.substr(eq + 1);
      has_inline = true;
    }
    const OptionSpec* s = nullptr;
    for (const auto& o : spec)
      if (o.name == name) s = &o;
    if (!s) return Status::error(format_error(command, 0, "unknown option '" + name + "'", "one of the options in `p2m " + command + " --help`"));
    if (!s->takes_value) {
      if (has_inline) return Status::error(format_error(command, 0, "option " + name + " takes no value", "", "'" + inline_value + "'"));
      a.values[name].push_back("");
      continue;
    }
    if (!s->repeatable && a.has(name))
      return Status::error(format_error(command, 0, "option " + name + " given twice", "once"));
    auto& vals = a.values[name];
    if (has_inline) {
      vals.push_back(inline_value);
    } else {
      if (i + 1 >= words.size() || (words[i + 1].rfind("--", 0) == 0 && words[i + 1].size() > 2))
        return Status::error(format_error(command, 0, "option " + name + " needs a value", "a value after " + name, "nothing"));
      vals.push_back(words[++i]);
    }
    while (s->multi_value && i + 1 < words.size() && words[i + 1].rfind("-", 0) != 0) vals.push_back(words[++i]);
  }
  return a;
}

Status parse_int_option(const Args& a, const std::string& option, int lo, int hi, int* out) {
  if (!a.has(option)) return Status::ok();
  const std::string v = a.get(option);
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || x < lo || x > hi)
    return Status::error(format_error(option, 0, "bad value", "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", "'" + v + "'"));
  *out = static_cast<int>(x);
  return Status::ok();
}

Status parse_double_option(const Args& a, const std::string& option, double lo, double hi, double* out) {
  if (!a.has(option)) return Status::ok();
  const std::string v = a.get(option);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi)
    return Status::error(format_error(option, 0, "bad value", "a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", "'" + v + "'"));
  *out = x;
  return Status::ok();
}

Status parse_on_off_option(const Args& a, const std::string& option, bool* out) {
  if (!a.has(option)) return Status::ok();
  const std::string v = a.get(option);
  if (v != "on" && v != "off") return Status::error(format_error(option, 0, "bad value", "on or off", "'" + v + "'"));
  *out = v == "on";
  return Status::ok();
}

}  // namespace p2m::app
