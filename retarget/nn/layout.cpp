// The failure message of a layout check (kept out of line: it builds strings, the checks only compare).
#include "retarget/nn/layout.h"

#include <string>

#include "retarget/nn/tensor.h"

namespace p2m::nn {

void fail_layout(const char* name, const int64_t* first, const int64_t* count, const int64_t* extent, int rank) {
  auto list = [rank](const int64_t* v) {
    std::string s = "[";
    for (int a = 0; a < rank; ++a) s += (a ? ", " : "") + std::to_string(v[a]);
    return s + "]";
  };
  bool one = true;
  for (int a = 0; a < rank; ++a) one = one && count[a] == 1;
  std::string what = "index " + list(first);
  if (!one) what += " counting " + list(count);
  fail(name, what + " outside extents " + list(extent) + " (a tiling or an offset computed for another shape?)");
}

}  // namespace p2m::nn
