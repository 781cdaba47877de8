// Always-on checks for programmer errors (a broken invariant, a misused API), in every build:
// `assert` is compiled out of Release, which is the build users run. Input from outside is
// never checked with this; it gets a returned Status.
#pragma once

namespace p2m {

// Prints `file:line: check failed: condition; hint` to stderr and aborts.
[[noreturn]] void check_failed(const char* file, int line, const char* condition, const char* hint);

}  // namespace p2m

// P2M_CHECK(cond, "what the caller must do instead"): the hint says how to fix the misuse.
#define P2M_CHECK(cond, hint)                                        \
  do {                                                               \
    if (!(cond)) ::p2m::check_failed(__FILE__, __LINE__, #cond, hint); \
  } while (0)
