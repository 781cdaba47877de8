// Block-masked conv1d: the input is split into stride phases so every tap is a contiguous row, and
// register-tiled kernels (conv_kernels.h) sum over the listed blocks' taps only. The input gradient
// works per input block over the output blocks that read it. Every output element is owned by one
// thread and summed in a fixed order, so results do not depend on the thread count.
#include "retarget/nn/block_conv.h"

#include <algorithm>

#include "retarget/nn/autograd.h"
#include "retarget/nn/bf16_kernels.h"
#include "retarget/nn/conv_kernels.h"
#include "retarget/nn/layout.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/precision.h"
#include "retarget/nn/thread_buffer.h"

namespace p2m::nn {
namespace {

// Floats after a kernel's input buffer that tile kernels may read (into lanes that are dropped); zeroed.
constexpr int64_t kTailFloats = 8 * kernels::kVL;
// The same for the bf16 buffers, in bf16 elements (a bf16 vector reads 32 of them).
constexpr int64_t kTailBf16 = 10 * bf16::kVecElems;
using bf16::Bf16;

// The conv's activations and their gradients: [B, C, T] with each channel a (block, c) pair.
Layout<4> blocked(const char* name, int batch, int blocks, int c, int t) {
  return Layout<4>::row_major(name, batch, blocks, c, t);
}

// An output block's weights, stored [c_out, listed block, c_in, K] (block_conv.h), as the rows of its
// product: [c_out, fan_in].
Layout<2> weight_rows(const BlockConvPlan& plan, int o) {
  return Layout<2>::row_major("block_conv weights of an output block [c_out, fan_in]", plan.spec().c_out, plan.fan_in(o));
}

// With layout checks on: what a tile kernel reads from `first` on, `reach` floats, lies inside the
// `capacity` floats of its buffer. For reads through row offsets and past the rows' valid ends, which
// are no box of a layout (boxes are checked by Layout::block).
void check_reach(const char* buffer, int64_t first, int64_t reach, int64_t capacity) {
  if constexpr (kCheckLayouts) (void)Layout<1>::row_major(buffer, capacity).row({first}, reach);
}
int64_t max_offset(const std::vector<int64_t>& off) { return kCheckLayouts ? *std::max_element(off.begin(), off.end()) : 0; }

// Strided taps become contiguous once each row is split into its stride phases: element p + s*u of a
// row goes to phase p, position u. Tap k of output t then reads phase k % s at k / s + t.
struct Phased {
  const float* data = nullptr;
  int len = 0;           // positions per phase
  Layout<5> by_block;    // [B, block, c_in, phase, u]
  Layout<3> by_row;      // the same floats as [B * C_in, phase, u]
  int64_t capacity = 0;  // floats the kernels may read: the layout's and kTailFloats zeros after it
};

Phased phased_layout(const char* name, int batch, const BlockConvSpec& sp, int t_in) {
  Phased ph;
  const int s = sp.stride;
  ph.len = (t_in + s - 1) / s;
  ph.by_block = Layout<5>::row_major(name, batch, sp.n_in_blocks, sp.c_in, s, ph.len);
  ph.by_row = Layout<3>::row_major(name, int64_t(batch) * sp.n_in_blocks * sp.c_in, s, ph.len);
  ph.capacity = ph.by_block.size() + kTailFloats;
  return ph;
}

// The vector width of the register tiles over time for rows of `tvecs` whole vectors.
int tile_vectors(int tvecs) { return tvecs >= 4 && kernels::kMaxNV >= 4 ? 4 : (tvecs >= 2 ? 2 : 1); }

// How rows of `tvecs` vectors become register tiles of nv vectors x up to max_mr rows. Rows of a single
// vector (t_out <= kVL: the stride-2 layers at the coarse level) take the tile's vectors from
// consecutive batch elements instead of consecutive times, so the tile is as wide as elsewhere; rows of
// two vectors (t_out <= 2 kVL) take two from each of two batch elements where four fit the registers
// (a 6 x 4 tile instead of 8 x 2: 10 loads per 24 products instead of 10 per 16). A tile then covers
// `pieces` batch elements of piece_t positions each (otherwise one of nv * kVL).
struct TileShape {
  int nv, max_mr;
  int pieces, piece_t;
  // Where the tile's vector v is read: (v % 2) * v_stride + (v / 2) * v_stride2 (tile_gemm).
  int64_t v_stride, v_stride2;
  Layout<3> out;  // the tile's outputs [row, piece, t]: rows nv * kVL floats apart
  // The offset of the tile's last vector from its first.
  int64_t last_vector() const { return ((nv - 1) % 2) * v_stride + ((nv - 1) / 2) * v_stride2; }
};
// lanes: outputs per vector; vector_elems: elements a vector reads (twice the lanes for bf16 pairs).
TileShape tile_shape(int tvecs, int batch, int64_t batch_stride, int lanes = kernels::kVL, int64_t vector_elems = kernels::kVL) {
  const bool across_batch = tvecs == 1 && batch % 2 == 0;
  const bool two_by_two = tvecs == 2 && batch % 2 == 0 && kernels::kMaxNV >= 4;
  TileShape ts;
  ts.nv = two_by_two ? 4 : across_batch ? (batch % 4 == 0 && kernels::kMaxNV >= 4 ? 4 : 2) : tile_vectors(tvecs);
  ts.max_mr = kernels::gemm_rows(ts.nv);
  ts.pieces = two_by_two ? 2 : across_batch ? ts.nv : 1;
  ts.piece_t = two_by_two ? 2 * lanes : across_batch ? lanes : ts.nv * lanes;
  ts.v_stride = across_batch ? batch_stride : vector_elems;
  ts.v_stride2 = two_by_two ? batch_stride : 2 * ts.v_stride;
  ts.out = Layout<3>::row_major("block_conv tile [row, piece, t]", ts.max_mr, ts.pieces, ts.piece_t);
  return ts;
}

// The input split into stride phases, in this thread's kPhasedInput buffer.
Phased split_phases(const float* x, int batch, const BlockConvSpec& sp, int t_in) {
  Phased ph = phased_layout("block_conv phased input", batch, sp, t_in);
  // Tile kernels read whole vectors past the last valid position, into lanes that are dropped; the
  // tail and the phases' unfilled last places are zeroed so that those reads stay finite. Everything
  // else is overwritten, so the buffer is not cleared as a whole.
  float* dst = thread_buffer(ThreadBuffer::kPhasedInput, ph.capacity);
  std::fill(dst + ph.by_block.size(), dst + ph.capacity, 0.0f);
  const int64_t rows = ph.by_row.extent(0);
  const auto x_rows = Layout<2>::row_major("block_conv input rows [B * C_in, t]", rows, t_in);
  const int s = sp.stride, len = ph.len;
  parallel_for(rows, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      const float* a = x + x_rows.row({r, 0}, t_in);
      for (int p = 0; p < s; ++p) {
        float* b = dst + ph.by_row.row({r, p, 0}, len);
        int u = 0;
        for (int t = p; t < t_in; ++u, t += s) b[u] = a[t];
        for (; u < len; ++u) b[u] = 0.0f;
      }
    }
  }, 64);
  ph.data = dst;
  return ph;
}

void check_input(const char* op, const Tensor& x, const BlockConvPlan& plan, const Tensor& w) {
  P2M_NN_CHECK(x.rank() == 3 && x.dim(1) == plan.in_channels(), op,
               "input " + x.shape().str() + " where the plan expects [B, " + std::to_string(plan.in_channels()) + ", T]");
  P2M_NN_CHECK(x.dim(2) >= plan.spec().kernel, op,
               "input length " + std::to_string(x.dim(2)) + " shorter than the kernel " + std::to_string(plan.spec().kernel));
  P2M_NN_CHECK(w.rank() == 1 && w.numel() == plan.weight_count(), op,
               "weight " + w.shape().str() + " where the plan stores [" + std::to_string(plan.weight_count()) + "]");
}

std::vector<int64_t> out_block_costs(const BlockConvPlan& plan) {
  std::vector<int64_t> c(plan.spec().n_out_blocks);
  for (int o = 0; o < plan.spec().n_out_blocks; ++o) c[o] = plan.fan_in(o) + 1;
  return c;
}

// The input gradient's work per input block: its readers' output channels.
std::vector<int64_t> in_block_costs(const BlockConvPlan& plan) {
  const BlockConvSpec& sp = plan.spec();
  std::vector<int64_t> c(sp.n_in_blocks);
  for (int i = 0; i < sp.n_in_blocks; ++i) c[i] = int64_t(plan.readers(i).size()) * sp.c_out + 1;
  return c;
}

// Per output block, the offsets of its taps in the phase-split input of one batch element.
std::vector<int64_t> tap_offsets(const BlockConvSpec& sp, const std::vector<int>& blocks, const Phased& ph) {
  std::vector<int64_t> off;
  for (int blk : blocks)
    for (int ci = 0; ci < sp.c_in; ++ci)
      for (int k = 0; k < sp.kernel; ++k) off.push_back(ph.by_block.at(0, blk, ci, k % sp.stride, k / sp.stride));
  return off;
}

// The bf16 forward pairs taps (k, k + 1) of a (block, c_in) row, so a weight pair is two neighbouring
// stored weights (an odd K gets a zero weight). Tap pair j at output t then reads x[s t + 2 j] and the
// next: for stride 1 the rows are stored as the pair stream (x[i], x[i + 1]) at element 2 i, for stride 2
// as the bf16 row itself (x[2 u], x[2 u + 1] are neighbours); either way output t + 1 reads two elements
// further on. Other strides (not used by the networks) stay fp32.
bool bf16_forward(const BlockConvSpec& sp) { return bf16_products() && (sp.stride == 1 || sp.stride == 2); }

struct Bf16Input {
  const Bf16* data = nullptr;
  Layout<4> at;          // [B, block, c_in, element]
  int64_t capacity = 0;  // elements the kernels may read: the layout's and kTailBf16 zeros after it
};

Bf16Input bf16_input(const float* x, int batch, const BlockConvSpec& sp, int t_in) {
  Bf16Input in;
  const int64_t row_len = sp.stride == 1 ? 2 * int64_t(t_in) : (t_in + 1) / 2 * 2;
  in.at = Layout<4>::row_major("block_conv bf16 input [B, block, c_in, element]", batch, sp.n_in_blocks, sp.c_in, row_len);
  in.capacity = in.at.size() + kTailBf16;
  Bf16* dst = reinterpret_cast<Bf16*>(thread_buffer(ThreadBuffer::kBf16Input, (in.capacity + 1) / 2));
  std::fill(dst + in.at.size(), dst + in.capacity, Bf16{0});
  const int64_t rows = int64_t(batch) * sp.n_in_blocks * sp.c_in;
  const auto x_rows = Layout<2>::row_major("block_conv input rows [B * C_in, t]", rows, t_in);
  const auto d_rows = Layout<2>::row_major("block_conv bf16 input rows [B * C_in, element]", rows, row_len);
  const bool pairs = sp.stride == 1;
  parallel_for(rows, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      const float* a = x + x_rows.row({r, 0}, t_in);
      Bf16* d = dst + d_rows.row({r, 0}, row_len);
      if (pairs) {
        bf16::interleave(a, a + 1, t_in, t_in - 1, d);
      } else {
        bf16::convert(a, t_in, d);
        if (t_in % 2) d[t_in] = 0;
      }
    }
  }, 64);
  in.data = dst;
  return in;
}

// All weights as [c_out, listed block, c_in, tap pair] pairs (the stored order, K rounded up to even).
const uint32_t* bf16_weights(const Tensor& w, const BlockConvPlan& plan) {
  const int k = plan.spec().kernel, kp = (k + 1) / 2;
  const int64_t groups = plan.weight_count() / k;
  uint32_t* dst = reinterpret_cast<uint32_t*>(thread_buffer(ThreadBuffer::kBf16Weights, groups * kp));
  const float* src = w.data();
  parallel_for(groups, [&](int64_t g0, int64_t g1) {
    bf16::convert_groups(src + g0 * k, g1 - g0, k, k, reinterpret_cast<Bf16*>(dst + g0 * kp), 2 * kp);
  }, 256);
  return dst;
}

// Per output block, the element offsets of its tap pairs in one batch element of the bf16 input.
std::vector<int64_t> bf16_tap_offsets(const BlockConvSpec& sp, const std::vector<int>& blocks, const Bf16Input& in) {
  std::vector<int64_t> off;
  const int kp = (sp.kernel + 1) / 2, step = sp.stride == 1 ? 4 : 2;
  for (int blk : blocks)
    for (int ci = 0; ci < sp.c_in; ++ci)
      for (int j = 0; j < kp; ++j) off.push_back(in.at.at(0, blk, ci, 0) + int64_t(step) * j);
  return off;
}

// bias (one per output channel) is added as tiles are written out; null for none.
Tensor forward_values(const Tensor& x, const Tensor& w, const BlockConvPlan& plan, const float* bias = nullptr) {
  const BlockConvSpec& sp = plan.spec();
  int batch = x.dim(0), t_in = x.dim(2), t_out = plan.out_length(t_in);
  Tensor y = Tensor::empty(Shape{batch, plan.out_channels(), t_out});
  const auto y_at = blocked("block_conv1d output [B, block, c_out, t]", batch, sp.n_out_blocks, sp.c_out, t_out);
  const auto bias_at = Layout<2>::row_major("block_conv1d bias [block, c_out]", sp.n_out_blocks, sp.c_out);
  const float* pw = w.data();
  float* py = y.data();
  const bool bf = bf16_forward(sp);
  Phased ph;
  Bf16Input in;
  const uint32_t* w2 = nullptr;
  TileShape ts;
  if (bf) {
    in = bf16_input(x.data(), batch, sp, t_in);
    w2 = bf16_weights(w, plan);
    ts = tile_shape((t_out + bf16::kLanes - 1) / bf16::kLanes, batch, in.at.stride(0), bf16::kLanes, bf16::kVecElems);
  } else {
    ph = split_phases(x.data(), batch, sp, t_in);
    ts = tile_shape((t_out + kernels::kVL - 1) / kernels::kVL, batch, ph.by_block.stride(0));
  }
  const int nv = ts.nv, max_mr = ts.max_mr, pieces = ts.pieces, piece_t = ts.piece_t;
  const int kp = (sp.kernel + 1) / 2;
  parallel_for_cost(out_block_costs(plan), [&](int64_t o_begin, int64_t o_end) {
    float* tile = thread_buffer(ThreadBuffer::kForwardTile, ts.out.size());
    for (int o = static_cast<int>(o_begin); o < o_end; ++o) {
      // fp32: n taps per row of weights; bf16: n tap pairs.
      const int n = bf ? static_cast<int>(sp.reads[o].size()) * sp.c_in * kp : plan.fan_in(o);
      const std::vector<int64_t> off = bf ? bf16_tap_offsets(sp, sp.reads[o], in) : tap_offsets(sp, sp.reads[o], ph);
      const int64_t off_max = max_offset(off);
      const auto w_at = weight_rows(plan, o);
      const auto w2_at = Layout<2>::row_major("block_conv bf16 weight pairs of an output block [c_out, pair]", sp.c_out, n);
      const float* wo = pw + plan.weight_offset(o);
      const uint32_t* w2o = bf ? w2 + plan.weight_offset(o) / sp.kernel * kp : nullptr;
      for (int b = 0; b < batch; b += pieces) {
        for (int co0 = 0; co0 < sp.c_out; co0 += max_mr) {
          int mr = std::min(max_mr, sp.c_out - co0);
          auto fn = bf ? nullptr : kernels::tile_gemm_for(mr, nv);
          auto fn16 = bf ? bf16::tile_gemm_for(mr, nv) : nullptr;
          for (int t0 = 0; t0 < t_out; t0 += piece_t) {
            float* out = tile + ts.out.block({0, 0, 0}, {mr, pieces, piece_t});
            if (bf) {
              const int64_t first = in.at.at(b, 0, 0, 0) + 2 * int64_t(t0);
              check_reach("block_conv bf16 input", first, off_max + ts.last_vector() + bf16::kVecElems, in.capacity);
              fn16(w2o + w2_at.block({co0, 0}, {mr, n}), w2_at.stride(0), in.data + first, off.data(), n, out, ts.out.stride(0),
                   ts.v_stride, ts.v_stride2);
            } else {
              const int64_t first = ph.by_block.at(b, 0, 0, 0, t0);
              check_reach("block_conv phased input", first, off_max + ts.last_vector() + kernels::kVL, ph.capacity);
              fn(wo + w_at.block({co0, 0}, {mr, n}), w_at.stride(0), ph.data + first, off.data(), n, out, ts.out.stride(0),
                 ts.v_stride, ts.v_stride2);
            }
            const int valid = std::min(piece_t, t_out - t0);
            for (int m = 0; m < mr; ++m)
              for (int pc = 0; pc < pieces; ++pc) {
                float* dst = py + y_at.row({b + pc, o, co0 + m, t0}, valid);
                const float* src = tile + ts.out.row({m, pc, 0}, valid);
                if (bias) {
                  const float bv = bias[bias_at.at(o, co0 + m)];
                  for (int t = 0; t < valid; ++t) dst[t] = src[t] + bv;
                } else {
                  std::copy_n(src, valid, dst);
                }
              }
          }
        }
      }
    }
  });
  return y;
}

// d_y copied with rows padded to whole vectors (zeros past t_out): tile kernels read whole vectors.
struct PaddedRows {
  const float* data = nullptr;
  int len = 0;           // floats per row: t_out rounded up to whole vectors
  Layout<4> by_block;    // [B, block, c_out, t]
  int64_t capacity = 0;  // floats the kernels may read: the layout's, and in a copy kTailFloats zeros after it
};

PaddedRows pad_rows(const float* g, int batch, const BlockConvSpec& sp, int t_out) {
  PaddedRows p;
  p.len = (t_out + kernels::kVL - 1) / kernels::kVL * kernels::kVL;
  p.by_block = blocked("block_conv padded output gradient [B, block, c_out, t]", batch, sp.n_out_blocks, sp.c_out, p.len);
  const int tvecs = p.len / kernels::kVL;
  if (p.len == t_out && tvecs % tile_vectors(tvecs) == 0) {
    p.data = g;  // rows already whole vectors and whole tiles: nothing is read past a row
    p.capacity = p.by_block.size();
    return p;
  }
  p.capacity = p.by_block.size() + kTailFloats;
  float* dst = thread_buffer(ThreadBuffer::kPaddedOutputGrad, p.capacity);
  std::fill(dst + p.by_block.size(), dst + p.capacity, 0.0f);
  p.data = dst;
  const int64_t rows = int64_t(batch) * sp.n_out_blocks * sp.c_out;
  const auto g_rows = Layout<2>::row_major("block_conv output gradient rows [B * C_out, t]", rows, t_out);
  const auto dst_rows = Layout<2>::row_major("block_conv padded output gradient rows [B * C_out, t]", rows, p.len);
  const int len = p.len;
  parallel_for(rows, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      float* d = dst + dst_rows.row({r, 0}, len);
      std::copy_n(g + g_rows.row({r, 0}, t_out), t_out, d);
      std::fill(d + t_out, d + len, 0.0f);
    }
  }, 256);
  return p;
}

// The input gradient's accumulator: split into stride phases (col2im adds tap k of output t at phase
// k % s, position k / s + t), zeroed. With one phase that layout is d_x itself, accumulated in place.
float* phase_accumulator(const Phased& split, int s, float* dx) {
  const int len = split.len;
  float* acc = s == 1 ? dx : thread_buffer(ThreadBuffer::kPhasedInputGrad, split.by_row.size());
  parallel_for(split.by_row.extent(0), [&](int64_t r0, int64_t r1) {
    std::fill(acc + split.by_row.at(r0, 0, 0), acc + split.by_row.at(r1 - 1, s - 1, len - 1) + 1, 0.0f);
  }, 64);
  return acc;
}

// Adds a tile's rows into the accumulator: tile row m is transposed-weight row q0 + m, whose (channel,
// tap) tap_of(q) gives; its `pieces` batch elements from b on, `valid` positions from t0 on.
template <class TapOf>
void add_tile_rows(const float* tile, const Layout<3>& tile_at, int q0, int mr, int pieces, int valid, int b, int i, int t0,
                   int s, const Phased& split, float* acc, const TapOf& tap_of) {
  for (int m = 0; m < mr; ++m) {
    const auto [ci, k] = tap_of(q0 + m);
    for (int pc = 0; pc < pieces; ++pc) {
      float* d = acc + split.by_block.row({b + pc, i, ci, k % s, k / s + t0}, valid);
      const float* src = tile + tile_at.row({m, pc, 0}, valid);
      for (int t = 0; t < valid; ++t) d[t] += src[t];
    }
  }
}

// d_x from the phase-split accumulator (nothing to do for stride 1, where it is d_x).
void gather_phases(const float* acc, const Phased& split, int s, int t_in, float* dx) {
  if (s == 1) return;
  const int len = split.len;
  const int64_t rows = split.by_row.extent(0);
  const auto dx_rows = Layout<2>::row_major("block_conv1d_input_grad rows [B * C_in, t]", rows, t_in);
  parallel_for(rows, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      float* b = dx + dx_rows.row({r, 0}, t_in);
      for (int p = 0; p < s; ++p) {
        const float* a = acc + split.by_row.row({r, p, 0}, len);
        for (int u = 0, t = p; t < t_in; ++u, t += s) b[t] = a[u];
      }
    }
  }, 64);
}

// The bf16 input gradient as the fp32 one below computes it (products of the transposed weights and d_y,
// then col2im), with the reduction over (reader, c_out) taken two output channels at a time: d_y's rows
// become pair streams of neighbouring channels (element 2 t holds channel 2 c at t, 2 t + 1 channel 2 c + 1;
// zero past an odd c_out) and each transposed weight row pairs the same two channels. Only the useful
// products are computed: t_out positions a tap row. The earlier correlation form (d_y zero-padded and
// convolved with flipped taps over every padded input position) spent (K - 1) / t_out more on the
// borders, plus whole vectors past each row's end: 1.5-2.1x the products at t_out 16-32.
Tensor input_grad_values_bf16(const Tensor& d_y, const Tensor& w, const BlockConvPlan& plan, int t_in) {
  const BlockConvSpec& sp = plan.spec();
  const int batch = d_y.dim(0), t_out = d_y.dim(2), s = sp.stride, k_taps = sp.kernel;
  Tensor dx = Tensor::empty(Shape{batch, plan.in_channels(), t_in});
  float* pdx = dx.data();
  const Phased dx_split = phased_layout("block_conv phased input gradient", batch, sp, t_in);
  float* acc = phase_accumulator(dx_split, s, pdx);
  // d_y as pair streams, rows padded with zeros to whole vectors.
  const int c_pairs = (sp.c_out + 1) / 2;
  const int g_len = (t_out + bf16::kLanes - 1) / bf16::kLanes * bf16::kLanes;
  const auto g_at = Layout<4>::row_major("block_conv bf16 output gradient pairs [B, block, channel pair, element]", batch,
                                         sp.n_out_blocks, c_pairs, 2 * int64_t(g_len));
  const int64_t capacity = g_at.size() + kTailBf16;
  Bf16* g2 = reinterpret_cast<Bf16*>(thread_buffer(ThreadBuffer::kBf16Input, (capacity + 1) / 2));
  std::fill(g2 + g_at.size(), g2 + capacity, Bf16{0});
  const auto gy_at = blocked("block_conv output gradient [B, block, c_out, t]", batch, sp.n_out_blocks, sp.c_out, t_out);
  const float* pg = d_y.data();
  parallel_for(int64_t(batch) * sp.n_out_blocks * c_pairs, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      const int c = static_cast<int>(r % c_pairs);
      const int o = static_cast<int>(r / c_pairs % sp.n_out_blocks), b = static_cast<int>(r / c_pairs / sp.n_out_blocks);
      const float* first = pg + gy_at.row({b, o, 2 * c, 0}, t_out);
      const float* second = 2 * c + 1 < sp.c_out ? pg + gy_at.row({b, o, 2 * c + 1, 0}, t_out) : nullptr;
      Bf16* dst = g2 + g_at.row({b, o, c, 0}, 2 * int64_t(g_len));
      bf16::interleave(first, second, t_out, second ? t_out : 0, dst);
      std::fill(dst + 2 * int64_t(t_out), dst + 2 * int64_t(g_len), Bf16{0});
    }
  }, 64);
  const TileShape ts = tile_shape(g_len / bf16::kLanes, batch, g_at.stride(0), bf16::kLanes, bf16::kVecElems);
  const int nv = ts.nv, max_mr = ts.max_mr, pieces = ts.pieces, piece_t = ts.piece_t;
  // Rows of the transposed weights: one per (k, c_in), tap-major, so that a tile's rows are different
  // channels at one tap and its col2im adds go to different d_x rows; with (c_in, k) order neighbouring
  // rows added into the same row one position apart, and each add's load waited on the previous store.
  const int rows = sp.c_in * k_taps;
  // Where a tile's vectors v % 2 and v / 2 step in d_x (tile_gemm_into): along a row, or to the next batch element.
  const int64_t dx_batch = dx_split.by_block.stride(0);
  const std::pair<int64_t, int64_t> into = pieces == 1                  ? std::pair<int64_t, int64_t>{bf16::kLanes, 2 * bf16::kLanes}
                                           : piece_t == 2 * bf16::kLanes ? std::pair<int64_t, int64_t>{bf16::kLanes, dx_batch}
                                                                         : std::pair<int64_t, int64_t>{dx_batch, 2 * dx_batch};
  const int64_t weights = plan.weight_count();
  Bf16* w16 = reinterpret_cast<Bf16*>(thread_buffer(ThreadBuffer::kBf16Weights, (weights + 1) / 2));
  const float* pw = w.data();
  parallel_for(weights, [&](int64_t e0, int64_t e1) { bf16::convert(pw + e0, e1 - e0, w16 + e0); }, 4096);
  parallel_for_cost(in_block_costs(plan), [&](int64_t i_begin, int64_t i_end) {
    float* tile = thread_buffer(ThreadBuffer::kInputGradTile, ts.out.size());
    for (int i = static_cast<int>(i_begin); i < i_end; ++i) {
      const auto& rd = plan.readers(i);
      if (rd.empty()) continue;
      // wt[(k, ci), (r, c)] = the pair (W_{o_r}[2 c, l_r, ci, k], W_{o_r}[2 c + 1, l_r, ci, k]);
      // off[(r, c)] = the pair row of (o_r, c) within a batch element.
      const auto column_at = Layout<2>::row_major("block_conv bf16 reader columns [reader, channel pair]", rd.size(), c_pairs);
      const int n = static_cast<int>(column_at.size());
      const auto wt_at = Layout<2>::row_major("block_conv bf16 transposed weight pairs [(k, c_in), (reader, pair)]", rows, n);
      uint32_t* wt = reinterpret_cast<uint32_t*>(thread_buffer(ThreadBuffer::kBf16InputGradWeights, wt_at.size()));
      std::vector<int64_t> off(n);
      std::vector<const Bf16*> even(n), odd(n);  // where column (r, c)'s two weight rows start (odd: null past c_out)
      for (size_t r = 0; r < rd.size(); ++r) {
        auto [o, l] = rd[r];
        const auto w_at = Layout<3>::row_major("block_conv weights of an output block [c_out, listed block, (c_in, k)]",
                                               sp.c_out, sp.reads[o].size(), rows);
        for (int c = 0; c < c_pairs; ++c) {
          const int64_t e = column_at.at(r, c);
          off[e] = g_at.at(0, o, c, 0);
          even[e] = w16 + plan.weight_offset(o) + w_at.row({2 * c, l, 0}, rows);
          odd[e] = 2 * c + 1 < sp.c_out ? w16 + plan.weight_offset(o) + w_at.row({2 * c + 1, l, 0}, rows) : nullptr;
        }
      }
      for (int q = 0; q < rows; ++q) {
        const int at = (q % sp.c_in) * k_taps + q / sp.c_in;  // (ci, k) in the stored [c_in, K] order
        uint32_t* dst = wt + wt_at.row({q, 0}, n);
        for (int e = 0; e < n; ++e) dst[e] = uint32_t(even[e][at]) | (odd[e] ? uint32_t(odd[e][at]) << 16 : 0u);
      }
      const int64_t off_max = max_offset(off);
      for (int b = 0; b < batch; b += pieces) {
        for (int q0 = 0; q0 < rows; q0 += max_mr) {
          const int mr = std::min(max_mr, rows - q0);
          auto fn16 = bf16::tile_gemm_for(mr, nv);
          // A tile whose rows share a tap and whose lanes are all inside the rows adds its products into d_x
          // itself (rows c_in apart at one shift), with no pass over a tile buffer.
          const int k_first = q0 / sp.c_in;
          const bool one_tap = (q0 + mr - 1) / sp.c_in == k_first;
          for (int t0 = 0; t0 < t_out; t0 += piece_t) {
            const int64_t first = g_at.at(b, 0, 0, 0) + 2 * int64_t(t0);
            check_reach("block_conv bf16 output gradient pairs", first, off_max + ts.last_vector() + bf16::kVecElems, capacity);
            if (one_tap && t0 + piece_t <= t_out) {
              const int ci0 = q0 % sp.c_in;
              float* d = acc + dx_split.by_block.block({b, i, ci0, k_first % s, k_first / s + t0}, {pieces, 1, mr, 1, piece_t});
              bf16::tile_gemm_into_for(mr, nv)(wt + wt_at.block({q0, 0}, {mr, n}), wt_at.stride(0), g2 + first, off.data(), n, d,
                                               dx_split.by_block.stride(2), ts.v_stride, ts.v_stride2, into.first, into.second);
              continue;
            }
            fn16(wt + wt_at.block({q0, 0}, {mr, n}), wt_at.stride(0), g2 + first, off.data(), n,
                 tile + ts.out.block({0, 0, 0}, {mr, pieces, piece_t}), ts.out.stride(0), ts.v_stride, ts.v_stride2);
            // col2im into the phase-split gradient: this input block's rows belong to this thread alone.
            add_tile_rows(tile, ts.out, q0, mr, pieces, std::min(piece_t, t_out - t0), b, i, t0, s, dx_split, acc,
                          [&](int q) { return std::pair<int, int>{q % sp.c_in, q / sp.c_in}; });
          }
        }
      }
    }
  });
  gather_phases(acc, dx_split, s, t_in, pdx);
  return dx;
}

Tensor input_grad_values(const Tensor& d_y, const Tensor& w, const BlockConvPlan& plan, int t_in) {
  const BlockConvSpec& sp = plan.spec();
  if (bf16_products()) return input_grad_values_bf16(d_y, w, plan, t_in);
  int batch = d_y.dim(0), t_out = d_y.dim(2);
  Tensor dx = Tensor::empty(Shape{batch, plan.in_channels(), t_in});
  int rows = sp.c_in * sp.kernel;  // of the transposed weights: one per (c_in, k)
  const float* pw = w.data();
  float* pdx = dx.data();
  const int s = sp.stride;
  const Phased dx_split = phased_layout("block_conv phased input gradient", batch, sp, t_in);
  float* acc = phase_accumulator(dx_split, s, pdx);
  const PaddedRows g = pad_rows(d_y.data(), batch, sp, t_out);
  const TileShape ts = tile_shape(g.len / kernels::kVL, batch, g.by_block.stride(0));
  const int nv = ts.nv, max_mr = ts.max_mr, pieces = ts.pieces, piece_t = ts.piece_t;
  parallel_for_cost(in_block_costs(plan), [&](int64_t i_begin, int64_t i_end) {
    float* tile = thread_buffer(ThreadBuffer::kInputGradTile, ts.out.size());
    for (int i = static_cast<int>(i_begin); i < i_end; ++i) {
      const auto& rd = plan.readers(i);
      if (rd.empty()) continue;
      // wt[(ci, k), (r, co)] = W_{o_r}[co, (l_r * c_in + ci) * K + k]: the transposed, stacked weight slices;
      // off[(r, co)] = the d_y row of (o_r, co) within a batch element.
      const auto column_at = Layout<2>::row_major("block_conv reader columns [reader, c_out]", rd.size(), sp.c_out);
      const int inner = static_cast<int>(column_at.size());
      const auto wt_at = Layout<2>::row_major("block_conv transposed weights [(c_in, k), (reader, c_out)]", rows, inner);
      float* wt = thread_buffer(ThreadBuffer::kInputGradWeights, wt_at.size());
      std::vector<int64_t> off(inner);
      std::vector<const float*> column(inner);  // where column (r, co) of wt starts in the stored weights
      for (size_t r = 0; r < rd.size(); ++r) {
        auto [o, l] = rd[r];
        const auto w_at = Layout<3>::row_major("block_conv weights of an output block [c_out, listed block, (c_in, k)]",
                                               sp.c_out, sp.reads[o].size(), rows);
        for (int co = 0; co < sp.c_out; ++co) {
          off[column_at.at(r, co)] = g.by_block.at(0, o, co, 0);
          column[column_at.at(r, co)] = pw + plan.weight_offset(o) + w_at.row({co, l, 0}, rows);
        }
      }
      // Row by row of wt: its writes are sequential, and the reads (one float from each of `inner` weight
      // rows) walk those rows in step, so they stay in L1 (column by column, the writes were strided).
      for (int q = 0; q < rows; ++q) {
        float* dst = wt + wt_at.row({q, 0}, inner);
        for (int e = 0; e < inner; ++e) dst[e] = column[e][q];
      }
      const int64_t off_max = max_offset(off);
      for (int b = 0; b < batch; b += pieces) {
        for (int q0 = 0; q0 < rows; q0 += max_mr) {
          int mr = std::min(max_mr, rows - q0);
          auto fn = kernels::tile_gemm_for(mr, nv);
          for (int t0 = 0; t0 < t_out; t0 += piece_t) {
            const int64_t first = g.by_block.at(b, 0, 0, t0);
            check_reach("block_conv padded output gradient", first, off_max + ts.last_vector() + kernels::kVL, g.capacity);
            fn(wt + wt_at.block({q0, 0}, {mr, inner}), wt_at.stride(0), g.data + first, off.data(), inner,
               tile + ts.out.block({0, 0, 0}, {mr, pieces, piece_t}), ts.out.stride(0), ts.v_stride, ts.v_stride2);
            // col2im into the phase-split gradient: this input block's rows belong to this thread alone.
            add_tile_rows(tile, ts.out, q0, mr, pieces, std::min(piece_t, t_out - t0), b, i, t0, s, dx_split, acc,
                          [&](int q) { return std::pair<int, int>{q / sp.kernel, q % sp.kernel}; });
          }
        }
      }
    }
  });
  gather_phases(acc, dx_split, s, t_in, pdx);
  return dx;
}

// The bf16 weight gradient pairs output times (t, t + 1): d_y rows in bf16 with an even length (a zero
// after an odd t_out), and each input row as a pair stream (element 2 i holds positions i and i + 1), so a
// vector read at 2 t gives every tap's pair. Stride 1 streams the row itself (the forward's layout);
// stride 2 streams each stride phase, phase 1's stream `half` elements after phase 0's (the halves form).
struct Bf16Taps {
  const Bf16* data = nullptr;
  Layout<4> at;          // [B, block, c_in, element]
  int64_t half = 0;      // stride 2: from phase 0's stream to phase 1's
  int64_t capacity = 0;  // elements the kernels may read: the layout's and kTailBf16 zeros after it
};

Bf16Taps bf16_phase_streams(const float* x, int batch, const BlockConvSpec& sp, int t_in) {
  const Phased ph = split_phases(x, batch, sp, t_in);  // two phases: sp.stride == 2
  Bf16Taps tp;
  const int len = ph.len;
  tp.half = 2 * int64_t(len);
  tp.at = Layout<4>::row_major("block_conv bf16 phase streams [B, block, c_in, element]", batch, sp.n_in_blocks, sp.c_in, 2 * tp.half);
  tp.capacity = tp.at.size() + kTailBf16;
  Bf16* dst = reinterpret_cast<Bf16*>(thread_buffer(ThreadBuffer::kBf16Input, (tp.capacity + 1) / 2));
  std::fill(dst + tp.at.size(), dst + tp.capacity, Bf16{0});
  const int64_t rows = ph.by_row.extent(0);
  const auto d_rows = Layout<3>::row_major("block_conv bf16 phase stream rows [B * C_in, phase, element]", rows, 2, tp.half);
  parallel_for(rows, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r)
      for (int p = 0; p < 2; ++p) {
        const float* a = ph.data + ph.by_row.row({r, p, 0}, len);
        bf16::interleave(a, a + 1, len, len - 1, dst + d_rows.row({r, p, 0}, tp.half));
      }
  }, 64);
  tp.data = dst;
  return tp;
}

struct Bf16GradRows {
  const Bf16* data = nullptr;
  Layout<4> at;  // [B, block, c_out, t] with t_out rounded up to even
};

Bf16GradRows bf16_grad_rows(const float* g, int batch, const BlockConvSpec& sp, int t_out) {
  Bf16GradRows p;
  const int len = (t_out + 1) / 2 * 2;
  p.at = blocked("block_conv bf16 output gradient rows [B, block, c_out, t]", batch, sp.n_out_blocks, sp.c_out, len);
  Bf16* dst = reinterpret_cast<Bf16*>(thread_buffer(ThreadBuffer::kBf16OutputGrad, (p.at.size() + 1) / 2));
  const int64_t rows = int64_t(batch) * sp.n_out_blocks * sp.c_out;
  const auto g_rows = Layout<2>::row_major("block_conv output gradient rows [B * C_out, t]", rows, t_out);
  const auto d_rows = Layout<2>::row_major("block_conv bf16 output gradient rows [B * C_out, t]", rows, len);
  parallel_for(rows, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      Bf16* d = dst + d_rows.row({r, 0}, len);
      bf16::convert(g + g_rows.row({r, 0}, t_out), t_out, d);
      if (len > t_out) d[t_out] = 0;
    }
  }, 256);
  p.data = dst;
  return p;
}

// The bf16 weight gradient of output block o (taps in the lanes: K <= 16).
void bf16_block_weight_grad(const BlockConvSpec& sp, int o, const Bf16GradRows& g, const Bf16Taps& taps, bool halves, int batch,
                            int t_out, float* dwo) {
  const int rows = static_cast<int>(sp.reads[o].size()) * sp.c_in;
  const auto dw_at = Layout<3>::row_major("block_conv weight gradient of an output block [c_out, (listed block, c_in), k]", sp.c_out,
                                          rows, sp.kernel);
  std::vector<int64_t> row_off(rows);
  for (int l = 0, q = 0; l < static_cast<int>(sp.reads[o].size()); ++l)
    for (int ci = 0; ci < sp.c_in; ++ci, ++q) row_off[q] = taps.at.at(0, sp.reads[o][l], ci, 0);
  const int t_pairs = (t_out + 1) / 2;
  // How far past a row's first element the kernel reads: a vector (two half vectors) at the last pair.
  const int64_t reach = halves ? taps.half + 4 * int64_t(t_pairs - 1) + bf16::kVecElems / 2 : 4 * int64_t(t_pairs - 1) + bf16::kVecElems;
  check_reach("block_conv bf16 tap streams", taps.at.at(batch - 1, 0, 0, 0), max_offset(row_off) + reach, taps.capacity);
  for (int c0 = 0; c0 < rows; c0 += bf16::kTapNC) {
    const int nc = std::min(bf16::kTapNC, rows - c0);
    for (int co0 = 0; co0 < sp.c_out; co0 += bf16::kTapMR) {
      const int mr = std::min(bf16::kTapMR, sp.c_out - co0);
      const Bf16* gb = g.data + g.at.block({0, o, co0, 0}, {batch, 1, mr, g.at.extent(3)});
      bf16::tile_tap_dot_for(mr, nc, halves)(gb, g.at.stride(2), g.at.stride(0), taps.data, row_off.data() + c0, taps.at.stride(0),
                                            taps.half, batch, t_pairs, sp.kernel, dwo + dw_at.block({co0, c0, 0}, {mr, nc, sp.kernel}),
                                            dw_at.stride(0));
    }
  }
}

Tensor weight_grad_values(const Tensor& d_y, const Tensor& x, const BlockConvPlan& plan) {
  const BlockConvSpec& sp = plan.spec();
  int batch = x.dim(0), t_in = x.dim(2), t_out = d_y.dim(2);
  Tensor dw = Tensor::empty(Shape{static_cast<int>(plan.weight_count())});
  float* pdw = dw.data();
  if (bf16_products() && sp.kernel <= bf16::kLanes && (sp.stride == 1 || (sp.stride == 2 && (sp.kernel + 1) / 2 <= bf16::kLanes / 2))) {
    const bool halves = sp.stride == 2;
    const Bf16GradRows g2 = bf16_grad_rows(d_y.data(), batch, sp, t_out);
    Bf16Taps taps;
    if (halves) {
      taps = bf16_phase_streams(x.data(), batch, sp, t_in);
    } else {
      const Bf16Input in = bf16_input(x.data(), batch, sp, t_in);
      taps.data = in.data;
      taps.at = in.at;
      taps.capacity = in.capacity;
    }
    parallel_for_cost(out_block_costs(plan), [&](int64_t o_begin, int64_t o_end) {
      for (int o = static_cast<int>(o_begin); o < o_end; ++o)
        bf16_block_weight_grad(sp, o, g2, taps, halves, batch, t_out, pdw + plan.weight_offset(o));
    });
    return dw;
  }
  const PaddedRows g = pad_rows(d_y.data(), batch, sp, t_out);
  int tvecs = g.len / kernels::kVL;
  // K <= kMaxTapVectors * kVL: taps in the lanes of nt vectors, one (listed block, c_in) row per
  // accumulator column. Stride 1 reads the (padded copy of the) input rows, stride 2 its two phases in the
  // two halves of each vector's lanes (each phase's ceil(K / 2) taps always fit nt halves); other strides
  // read an im2col copy with nt tap vectors per output position.
  const int nt = (sp.kernel + kernels::kVL - 1) / kernels::kVL, tap_lanes = nt * kernels::kVL;
  const bool taps_in_lanes = nt <= kernels::kMaxTapVectors;
  const bool halves = taps_in_lanes && sp.stride == 2;
  // Where the kernels read each (block, c_in) row's taps: the phase-split input, or the im2col copy.
  // tap_step is the kernels' x_tstride (conv_kernels.h): the distance from a position to the next in
  // the input itself (stride 1), from phase 0 to phase 1 (halves), or from one tap vector to the next.
  Phased ph;
  Layout<5> tap_at;
  const float* tap_rows = nullptr;
  int64_t tap_step = 1, tap_capacity = 0;
  if (!taps_in_lanes || sp.stride == 1 || halves) {
    ph = split_phases(x.data(), batch, sp, t_in);
    tap_at = ph.by_block;
    tap_rows = ph.data;
    tap_step = halves ? ph.by_block.stride(3) : ph.by_block.stride(4);
    tap_capacity = ph.capacity;
  } else {
    const int64_t rows_all = int64_t(batch) * plan.in_channels();
    tap_at = Layout<5>::row_major("block_conv im2col [B, block, c_in, t, lane]", batch, sp.n_in_blocks, sp.c_in, t_out,
                                  tap_lanes);
    const auto col_rows = Layout<3>::row_major("block_conv im2col rows [B * C_in, t, lane]", rows_all, t_out, tap_lanes);
    const auto x_rows = Layout<2>::row_major("block_conv input rows [B * C_in, t]", rows_all, t_in);
    tap_step = tap_at.stride(3);
    tap_capacity = tap_at.size();
    float* col = thread_buffer(ThreadBuffer::kIm2col, col_rows.size());
    const float* px = x.data();
    const int k_taps = sp.kernel, s = sp.stride;
    parallel_for(rows_all, [&](int64_t r0, int64_t r1) {
      for (int64_t r = r0; r < r1; ++r)
        for (int t = 0; t < t_out; ++t) {
          float* c = col + col_rows.row({r, t, 0}, tap_lanes);
          std::copy_n(px + x_rows.row({r, int64_t(t) * s}, k_taps), k_taps, c);
          std::fill(c + k_taps, c + tap_lanes, 0.0f);
        }
    }, 16);
    tap_rows = col;
  }
  parallel_for_cost(out_block_costs(plan), [&](int64_t o_begin, int64_t o_end) {
    for (int o = static_cast<int>(o_begin); o < o_end; ++o) {
      float* dwo = pdw + plan.weight_offset(o);
      if (taps_in_lanes) {
        const int rows = static_cast<int>(sp.reads[o].size()) * sp.c_in;
        // This block's weight gradient as [c_out, (listed block, c_in), k]: one accumulator column per row.
        const auto dw_at = Layout<3>::row_major("block_conv weight gradient of an output block [c_out, (listed block, c_in), k]",
                                                sp.c_out, rows, sp.kernel);
        std::vector<int64_t> row_off(rows);
        for (int l = 0, q = 0; l < static_cast<int>(sp.reads[o].size()); ++l)
          for (int ci = 0; ci < sp.c_in; ++ci, ++q) row_off[q] = tap_at.at(0, sp.reads[o][l], ci, 0, 0);
        const int64_t off_max = max_offset(row_off);
        // How far past a row's first float the kernels read: a tap vector (two halves) at each of t_out positions.
        const int64_t tap_reach = halves ? tap_step + (t_out - 1) + tap_lanes / 2 : (t_out - 1) * tap_step + tap_lanes;
        check_reach("block_conv tap rows", tap_at.at(batch - 1, 0, 0, 0, 0), off_max + tap_reach, tap_capacity);
        const int tile_nc = kernels::tap_columns(nt), tile_mr = kernels::tap_rows(nt);
        for (int c0 = 0; c0 < rows; c0 += tile_nc) {
          int nc = std::min(tile_nc, rows - c0);
          for (int co0 = 0; co0 < sp.c_out; co0 += tile_mr) {
            int mr = std::min(tile_mr, sp.c_out - co0);
            const float* gb = g.data + g.by_block.block({0, o, co0, 0}, {batch, 1, mr, t_out});
            kernels::tile_tap_dot_for(mr, nc, halves, nt)(gb, g.by_block.stride(2), g.by_block.stride(0), tap_rows,
                                                      row_off.data() + c0, tap_at.stride(0), tap_step, batch, t_out, sp.kernel,
                                                      dwo + dw_at.block({co0, c0, 0}, {mr, nc, sp.kernel}), dw_at.stride(0));
          }
        }
        continue;
      }
      const int n = plan.fan_in(o);
      const std::vector<int64_t> off = tap_offsets(sp, sp.reads[o], ph);
      const int64_t off_max = max_offset(off);
      check_reach("block_conv phased input", ph.by_block.at(batch - 1, 0, 0, 0, 0), off_max + tvecs * kernels::kVL, ph.capacity);
      const auto dw_at = weight_rows(plan, o);
      // Input rows outside, output channels inside: one tile's input rows (NR x batch x len) stay in L1
      // while every output channel of the block reads them, instead of streaming the block's whole input
      // once per channel tile. Each element still sums over (b, t) in the same order.
      for (int r0 = 0; r0 < n; r0 += kernels::kDotNR) {
        int nr = std::min(kernels::kDotNR, n - r0);
        for (int co0 = 0; co0 < sp.c_out; co0 += kernels::kDotMR) {
          int mr = std::min(kernels::kDotMR, sp.c_out - co0);
          const float* gb = g.data + g.by_block.block({0, o, co0, 0}, {batch, 1, mr, g.len});
          kernels::tile_dot_for(mr, nr)(gb, g.by_block.stride(2), g.by_block.stride(0), ph.data, off.data() + r0,
                                        ph.by_block.stride(0), batch, tvecs, dwo + dw_at.block({co0, r0}, {mr, nr}),
                                        dw_at.stride(0));
        }
      }
    }
  });
  return dw;
}

void check_grad_output(const char* op, const Tensor& d_y, const BlockConvPlan& plan, int t_out_expected) {
  P2M_NN_CHECK(d_y.rank() == 3 && d_y.dim(1) == plan.out_channels() && d_y.dim(2) == t_out_expected, op,
               "output gradient " + d_y.shape().str() + " where the plan expects [B, " +
                   std::to_string(plan.out_channels()) + ", " + std::to_string(t_out_expected) + "]");
}

}  // namespace

std::shared_ptr<const BlockConvPlan> BlockConvPlan::make(BlockConvSpec spec) {
  const char* op = "BlockConvPlan::make";
  P2M_NN_CHECK(spec.n_in_blocks > 0 && spec.c_in > 0 && spec.n_out_blocks > 0 && spec.c_out > 0, op,
               "block counts and channels per block must be positive");
  P2M_NN_CHECK(spec.kernel > 0 && spec.stride > 0, op, "kernel and stride must be positive");
  P2M_NN_CHECK(static_cast<int>(spec.reads.size()) == spec.n_out_blocks, op,
               "reads lists " + std::to_string(spec.reads.size()) + " output blocks; expected " +
                   std::to_string(spec.n_out_blocks));
  auto plan = std::shared_ptr<BlockConvPlan>(new BlockConvPlan());
  plan->readers_.resize(spec.n_in_blocks);
  plan->offsets_.push_back(0);
  for (int o = 0; o < spec.n_out_blocks; ++o) {
    const auto& r = spec.reads[o];
    P2M_NN_CHECK(!r.empty(), op, "output block " + std::to_string(o) + " reads no input block");
    for (size_t l = 0; l < r.size(); ++l) {
      P2M_NN_CHECK(r[l] >= 0 && r[l] < spec.n_in_blocks, op,
                   "output block " + std::to_string(o) + " reads block " + std::to_string(r[l]) + " of " +
                       std::to_string(spec.n_in_blocks));
      P2M_NN_CHECK(l == 0 || r[l] > r[l - 1], op, "reads of output block " + std::to_string(o) + " must ascend without repeats");
      plan->readers_[r[l]].push_back({o, static_cast<int>(l)});
    }
    plan->offsets_.push_back(plan->offsets_.back() + int64_t(spec.c_out) * int64_t(r.size()) * spec.c_in * spec.kernel);
  }
  plan->spec_ = std::move(spec);
  return plan;
}

std::shared_ptr<const BlockConvPlan> BlockConvPlan::dense(int c_in, int c_out, int kernel, int stride) {
  return make(BlockConvSpec{1, c_in, 1, c_out, kernel, stride, {{0}}});
}

int64_t BlockConvPlan::forward_macs(int batch, int t_out) const { return weight_count() * batch * t_out; }

Tensor block_conv1d(const Tensor& x, const Tensor& w, const BlockConvPlanPtr& plan) {
  check_input("block_conv1d", x, *plan, w);
  Tensor y = forward_values(x, w, *plan);
  int t_in = x.dim(2);
  return record(y, "block_conv1d", {x, w}, [x, w, plan, t_in](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? block_conv1d_input_grad(g, w, plan, t_in) : Tensor(),
                               needs[1] ? block_conv1d_weight_grad(g, x, plan) : Tensor()};
  });
}

Tensor block_conv1d_input_grad(const Tensor& d_y, const Tensor& w, const BlockConvPlanPtr& plan, int t_in) {
  const char* op = "block_conv1d_input_grad";
  P2M_NN_CHECK(t_in >= plan->spec().kernel, op, "input length " + std::to_string(t_in) + " shorter than the kernel");
  check_grad_output(op, d_y, *plan, plan->out_length(t_in));
  P2M_NN_CHECK(w.rank() == 1 && w.numel() == plan->weight_count(), op,
               "weight " + w.shape().str() + " where the plan stores [" + std::to_string(plan->weight_count()) + "]");
  Tensor dx = input_grad_values(d_y, w, *plan, t_in);
  return record(dx, op, {d_y, w}, [d_y, w, plan](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? block_conv1d(g, w, plan) : Tensor(),
                               needs[1] ? block_conv1d_weight_grad(d_y, g, plan) : Tensor()};
  });
}

Tensor block_conv1d_weight_grad(const Tensor& d_y, const Tensor& x, const BlockConvPlanPtr& plan) {
  const char* op = "block_conv1d_weight_grad";
  P2M_NN_CHECK(x.rank() == 3 && x.dim(1) == plan->in_channels() && x.dim(2) >= plan->spec().kernel, op,
               "input " + x.shape().str() + " where the plan expects [B, " + std::to_string(plan->in_channels()) + ", T >= K]");
  check_grad_output(op, d_y, *plan, plan->out_length(x.dim(2)));
  P2M_NN_CHECK(d_y.dim(0) == x.dim(0), op, "batch of " + d_y.shape().str() + " and " + x.shape().str() + " differ");
  Tensor dw = weight_grad_values(d_y, x, *plan);
  int t_in = x.dim(2);
  return record(dw, op, {d_y, x}, [d_y, x, plan, t_in](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? block_conv1d(x, g, plan) : Tensor(),
                               needs[1] ? block_conv1d_input_grad(d_y, g, plan, t_in) : Tensor()};
  });
}

Tensor skeleton_conv(const Tensor& x, const Tensor& w, const Tensor& bias, const BlockConvPlanPtr& plan, int pad) {
  Tensor xp = pad_reflect(x, pad);
  if (!bias.defined()) return block_conv1d(xp, w, plan);
  const int c_out = plan->out_channels();
  P2M_NN_CHECK(bias.rank() == 1 && bias.dim(0) == c_out, "skeleton_conv",
               "bias " + bias.shape().str() + " for " + std::to_string(c_out) + " output channels");
  check_input("skeleton_conv", xp, *plan, w);
  // The bias is added while the conv writes its output (no extra pass); its gradient sums over batch and time.
  Tensor y = forward_values(xp, w, *plan, bias.data());
  const int t_in = xp.dim(2);
  return record(y, "skeleton_conv", {xp, w, bias}, [xp, w, plan, t_in, c_out](const Tensor& g, const std::vector<bool>& needs) {
    return std::vector<Tensor>{needs[0] ? block_conv1d_input_grad(g, w, plan, t_in) : Tensor(),
                               needs[1] ? block_conv1d_weight_grad(g, xp, plan) : Tensor(),
                               needs[2] ? reshape(sum_to(g, Shape{1, c_out, 1}), Shape{c_out}) : Tensor()};
  });
}

Tensor conv1d(const Tensor& x, const Tensor& w, const Tensor& bias, int stride, int pad) {
  P2M_NN_CHECK(w.rank() == 3 && x.rank() == 3 && x.dim(1) == w.dim(1), "conv1d",
               "input " + x.shape().str() + " does not fit weight " + w.shape().str() + " [C_out, C_in, K]");
  auto plan = BlockConvPlan::dense(w.dim(1), w.dim(0), w.dim(2), stride);
  return skeleton_conv(x, reshape(w, Shape{static_cast<int>(w.numel())}), bias, plan, pad);
}

}  // namespace p2m::nn
