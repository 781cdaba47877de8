// Run-time choice of the products' precision; the bf16 kernels themselves are in bf16_kernels.cpp.
#include "retarget/nn/precision.h"

#include "retarget/nn/tensor.h"

namespace p2m::nn {
namespace {

thread_local MatmulPrecision t_precision = MatmulPrecision::kFp32;

}  // namespace

bool cpu_has_bf16() {
#if defined(__x86_64__) || defined(__i386__)
  // cpuid through the compiler's runtime: also checks that the OS saves the AVX-512 state.
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512bf16");
  return has;
#else
  return false;
#endif
}

bool resolve_precision(MatmulPrecision requested, MatmulPrecision* resolved, std::string* error) {
  switch (requested) {
    case MatmulPrecision::kAuto: *resolved = cpu_has_bf16() ? MatmulPrecision::kBf16 : MatmulPrecision::kFp32; return true;
    case MatmulPrecision::kFp32: *resolved = MatmulPrecision::kFp32; return true;
    case MatmulPrecision::kBf16:
      if (!cpu_has_bf16()) {
        *error = "precision bf16: this CPU has no AVX-512 BF16 (avx512_bf16 in /proc/cpuinfo); expected auto or fp32";
        return false;
      }
      *resolved = MatmulPrecision::kBf16;
      return true;
  }
  *error = "precision: unknown value";
  return false;
}

MatmulPrecision matmul_precision() { return t_precision; }

PrecisionGuard::PrecisionGuard(MatmulPrecision resolved) : previous_(t_precision) {
  P2M_NN_CHECK(resolved != MatmulPrecision::kAuto, "PrecisionGuard", "takes a resolved precision: call resolve_precision first");
  P2M_NN_CHECK(resolved != MatmulPrecision::kBf16 || cpu_has_bf16(), "PrecisionGuard",
               "bf16 on a CPU without AVX-512 BF16: check with resolve_precision first");
  t_precision = resolved;
}
PrecisionGuard::~PrecisionGuard() { t_precision = previous_; }

const char* precision_name(MatmulPrecision p) {
  switch (p) {
    case MatmulPrecision::kAuto: return "auto";
    case MatmulPrecision::kFp32: return "fp32";
    case MatmulPrecision::kBf16: return "bf16";
  }
  return "?";
}

bool parse_precision(std::string_view name, MatmulPrecision* out) {
  for (MatmulPrecision p : {MatmulPrecision::kAuto, MatmulPrecision::kFp32, MatmulPrecision::kBf16})
    if (name == precision_name(p)) {
      *out = p;
      return true;
    }
  return false;
}

}  // namespace p2m::nn
