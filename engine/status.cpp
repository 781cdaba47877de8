// The single formatter of the project's error lines.
#include "engine/status.h"

namespace p2m {

std::string format_error(const std::string& file, int line, const std::string& what,
                         const std::string& expected, const std::string& found) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": " + what;
  if (!expected.empty()) {
    s += "; expected " + expected;
    if (!found.empty()) s += ", found " + found;
  } else if (!found.empty()) {
    s += "; found " + found;
  }
  return s;
}

}  // namespace p2m
