// The one place an always-on check reports and stops.
#include "engine/check.h"

#include <cstdio>
#include <cstdlib>

namespace p2m {

void check_failed(const char* file, int line, const char* condition, const char* hint) {
  std::fprintf(stderr, "%s:%d: check failed: %s; %s\n", file, line, condition, hint);
  std::abort();
}

}  // namespace p2m
