// The CLI's --json outputs: nlohmann-json's ordered_json, so keys come out in the order written
// (as people read them), printed as one line on stdout.
#pragma once

#include <cstdio>

#include <nlohmann/json.hpp>

namespace p2m::app {

using Json = nlohmann::ordered_json;

// Names come from files and need not be UTF-8: a bad byte prints as U+FFFD instead of throwing.
// NaN and infinities print as null (JSON has neither).
inline void print_json(const Json& j) {
  std::printf("%s\n", j.dump(-1, ' ', false, Json::error_handler_t::replace).c_str());
}

}  // namespace p2m::app
