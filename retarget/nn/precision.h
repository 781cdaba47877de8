// The precision of the products of the skeleton convolutions and the per-row (critic) layers:
// fp32, or bfloat16 operands with fp32 accumulation (AVX-512 BF16's vdpbf16ps) where the CPU has it.
// Parameters, gradients, optimiser state and everything outside those products stay fp32.
#pragma once

#include <string>
#include <string_view>

namespace p2m::nn {

enum class MatmulPrecision { kAuto, kFp32, kBf16 };

// Whether this CPU executes AVX-512 BF16 (checked at run time, whatever the compile flags).
bool cpu_has_bf16();

// kAuto becomes kBf16 where cpu_has_bf16(), else kFp32. kBf16 on a CPU without it: false, with the
// reason in *error (an outside failure: the user asked for it). Otherwise true and *resolved set.
bool resolve_precision(MatmulPrecision requested, MatmulPrecision* resolved, std::string* error);

// The precision this thread's ops use for their products (read when an op is called); kFp32 unless a
// PrecisionGuard is alive on this thread.
MatmulPrecision matmul_precision();
inline bool bf16_products() { return matmul_precision() == MatmulPrecision::kBf16; }

// Sets this thread's product precision while alive; takes a resolved value (kFp32, or kBf16 where the
// CPU has it: resolve_precision first).
class PrecisionGuard {
 public:
  explicit PrecisionGuard(MatmulPrecision resolved);
  ~PrecisionGuard();
  PrecisionGuard(const PrecisionGuard&) = delete;
  PrecisionGuard& operator=(const PrecisionGuard&) = delete;

 private:
  MatmulPrecision previous_;
};

// "auto", "fp32", "bf16".
const char* precision_name(MatmulPrecision p);
bool parse_precision(std::string_view name, MatmulPrecision* out);

}  // namespace p2m::nn
