// Named layouts of the kernels' flat float buffers (internal to p2m_nn), as ggml names a tensor's
// extents and strides (ne, nb; here in elements, not bytes): a kernel writes y.at(b, block, c, t)
// instead of spelling out ((b * blocks + block) * c_block + c) * t_len + t.
// With P2M_NN_CHECK_LAYOUTS (a CMake option, always on in Debug builds) every index, row and block is
// checked against the extents, and a miss aborts like P2M_NN_CHECK naming the buffer, the index and the
// extents: a changed tiling that would read or write another row fails at once instead of silently.
// Off, an offset is the same integer arithmetic as the spelled-out form.
#pragma once

#include <array>
#include <cstdint>

#ifndef P2M_NN_CHECK_LAYOUTS
#define P2M_NN_CHECK_LAYOUTS 0
#endif

namespace p2m::nn {

// For checks that cost work of their own (a tile kernel's furthest read), done only when checking.
inline constexpr bool kCheckLayouts = P2M_NN_CHECK_LAYOUTS != 0;

// Aborts with "p2m::nn::<name>: index [i0, i1, ...] outside extents [n0, n1, ...]" (with the counts of a
// row or block that does not fit).
[[noreturn]] void fail_layout(const char* name, const int64_t* first, const int64_t* count, const int64_t* extent, int rank);

// Checked is a template argument (not only the macro) so that a test can check in any build.
template <int R, bool Checked = kCheckLayouts>
class Layout {
  static_assert(R >= 1 && R <= 6, "Layout: 1 to 6 axes");

 public:
  using Index = std::array<int64_t, R>;

  Layout() = default;
  // Row-major: the last axis contiguous. `name` names the buffer and its axes, e.g.
  // "block_conv phased input [B, block, c_in, phase, u]", for the failure message.
  template <class... N>
  static Layout row_major(const char* name, N... extents) {
    static_assert(sizeof...(N) == R, "Layout::row_major: one extent per axis");
    Layout l(name, Index{static_cast<int64_t>(extents)...}, Index{});
    int64_t s = 1;
    for (int a = R - 1; a >= 0; --a) {
      l.stride_[a] = s;
      s *= l.extent_[a];
    }
    return l;
  }
  // Any strides: 0 repeats the axis (a broadcast), a permutation's strides read another's buffer.
  static Layout strided(const char* name, const Index& extents, const Index& strides) { return Layout(name, extents, strides); }

  int64_t extent(int axis) const { return extent_[axis]; }
  int64_t stride(int axis) const { return stride_[axis]; }
  // Elements of the index space: the floats of a row-major buffer.
  int64_t size() const {
    int64_t n = 1;
    for (int64_t e : extent_) n *= e;
    return n;
  }

  template <class... I>
  int64_t at(I... index) const {
    static_assert(sizeof...(I) == R, "Layout::at: one index per axis");
    const Index i{static_cast<int64_t>(index)...};
    if constexpr (Checked) check(i, ones());
    return offset(i);
  }
  // The offset of `count` consecutive elements along the last axis from `first` (what a loop reads or
  // writes from a row pointer), checked as a whole; an empty run may start one past the end.
  int64_t row(const Index& first, int64_t count) const {
    Index c = ones();
    c[R - 1] = count;
    if constexpr (Checked) check(first, c);
    return offset(first);
  }
  // The offset of the box of `count[a]` indices from `first[a]` on every axis (what a tile kernel
  // touches), checked as a whole.
  int64_t block(const Index& first, const Index& count) const {
    if constexpr (Checked) check(first, count);
    return offset(first);
  }

 private:
  Layout(const char* name, const Index& extents, const Index& strides) : name_(name), extent_(extents), stride_(strides) {}

  static Index ones() {
    Index c;
    c.fill(1);
    return c;
  }
  int64_t offset(const Index& i) const {
    int64_t o = 0;
    for (int a = 0; a < R; ++a) o += i[a] * stride_[a];
    return o;
  }
  void check(const Index& first, const Index& count) const {
    bool ok = true;
    for (int a = 0; a < R; ++a) ok = ok && first[a] >= 0 && count[a] >= 0 && first[a] + count[a] <= extent_[a];
    if (!ok) fail_layout(name_, first.data(), count.data(), extent_.data(), R);
  }

  const char* name_ = "layout";
  Index extent_{};
  Index stride_{};
};

}  // namespace p2m::nn
