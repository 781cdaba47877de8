// Instantiations of the block convolution's tile kernels, chosen at run time by tile shape.
#include "retarget/nn/conv_kernels.h"

#include <utility>

namespace p2m::nn::kernels {
namespace {

template <int NV, bool Acc, int... MR>
constexpr TileFn pick(int mr, std::integer_sequence<int, MR...>) {
  TileFn fns[] = {&tile_gemm<MR + 1, NV, Acc>...};
  return fns[mr - 1];
}

template <int MR, int... NR>
constexpr DotFn pick_dot(int nr, std::integer_sequence<int, NR...>) {
  DotFn fns[] = {&tile_dot<MR, NR + 1>...};
  return fns[nr - 1];
}

template <int MR, bool Halves, int NT, int... NC>
constexpr TapDotFn pick_tap(int nc, std::integer_sequence<int, NC...>) {
  TapDotFn fns[] = {&tile_tap_dot<MR, NC + 1, Halves, NT>...};
  return fns[nc - 1];
}

template <bool Halves, int NT, int... MR>
TapDotFn pick_tap_rows(int mr, int nc, std::integer_sequence<int, MR...>) {
  const TapDotFn fns[] = {pick_tap<MR + 1, Halves, NT>(nc, std::make_integer_sequence<int, tap_columns(NT)>{})...};
  return fns[mr - 1];
}

template <bool Halves, int NT>
TapDotFn pick_tap_rows(int mr, int nc) {
  return pick_tap_rows<Halves, NT>(mr, nc, std::make_integer_sequence<int, tap_rows(NT)>{});
}

}  // namespace

TapDotFn tile_tap_dot_for(int mr, int nc, bool halves, int nt) {
  if (nt >= 2) return halves ? pick_tap_rows<true, 2>(mr, nc) : pick_tap_rows<false, 2>(mr, nc);
  return halves ? pick_tap_rows<true, 1>(mr, nc) : pick_tap_rows<false, 1>(mr, nc);
}

DotFn tile_dot_for(int mr, int nr) {
  auto seq = std::make_integer_sequence<int, kDotNR>{};
  switch (mr) {
    case 1: return pick_dot<1>(nr, seq);
    case 2: return pick_dot<2>(nr, seq);
    case 3: return pick_dot<3>(nr, seq);
    default: return pick_dot<4>(nr, seq);
  }
}

namespace {

template <bool Acc>
TileFn pick_gemm(int mr, int nv) {
  auto seq = std::make_integer_sequence<int, kMaxMR>{};
  switch (nv) {
    case 1: return pick<1, Acc>(mr, seq);
    case 2: return pick<2, Acc>(mr, seq);
    default: return pick<4, Acc>(mr, seq);
  }
}

}  // namespace

TileFn tile_gemm_for(int mr, int nv, bool accumulate) {
  return accumulate ? pick_gemm<true>(mr, nv) : pick_gemm<false>(mr, nv);
}

}  // namespace p2m::nn::kernels
