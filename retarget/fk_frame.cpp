// Per-frame FK and its reverse pass. Rotations are 3x3 row-major; G_k is joint k's rotation in the root
// frame (G_root = identity), Q_k its position: Q_k = Q_p + G_p o_k, G_k = G_p R_k.
#include "retarget/fk_frame.h"

#include <cmath>
#include <cstring>

#include "retarget/fk_tensor.h"

namespace p2m::retarget {
namespace {

constexpr float kNormEps = 1e-12f;  // as nn::normalize

struct Mat3 {
  float m[9];
};

inline float dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross3(const float* a, const float* b, float* r) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

// c = a b
inline Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.m[3 * i + j] = a.m[3 * i] * b.m[j] + a.m[3 * i + 1] * b.m[3 + j] + a.m[3 * i + 2] * b.m[6 + j];
  return c;
}
// r = a v
inline void apply(const Mat3& a, const float* v, float* r) {
  for (int i = 0; i < 3; ++i) r[i] = a.m[3 * i] * v[0] + a.m[3 * i + 1] * v[1] + a.m[3 * i + 2] * v[2];
}
// r += a^T v
inline void apply_transposed_add(const Mat3& a, const float* v, float* r) {
  for (int j = 0; j < 3; ++j) r[j] += a.m[j] * v[0] + a.m[3 + j] * v[1] + a.m[6 + j] * v[2];
}

// Gram-Schmidt of one joint's 6D, with what its adjoint needs.
struct GramSchmidt {
  Mat3 r;          // rows b1, b2, b3
  float n1, n2;    // the two norms
  float u[3], s;   // u = a2 - s b1, s = b1 . a2
};

GramSchmidt gram_schmidt(const float* six) {
  GramSchmidt g;
  const float* a1 = six;
  const float* a2 = six + 3;
  g.n1 = std::sqrt(dot3(a1, a1) + kNormEps);
  float* b1 = g.r.m;
  float* b2 = g.r.m + 3;
  for (int c = 0; c < 3; ++c) b1[c] = a1[c] / g.n1;
  g.s = dot3(b1, a2);
  for (int c = 0; c < 3; ++c) g.u[c] = a2[c] - g.s * b1[c];
  g.n2 = std::sqrt(dot3(g.u, g.u) + kNormEps);
  for (int c = 0; c < 3; ++c) b2[c] = g.u[c] / g.n2;
  cross3(b1, b2, g.r.m + 6);
  return g;
}

// d_six (a1, a2) from the gradient of the rotation's rows.
void gram_schmidt_adjoint(const GramSchmidt& g, const float* six, const Mat3& d_r, float* d_six) {
  const float* b1 = g.r.m;
  const float* b2 = g.r.m + 3;
  float db1[3], db2[3], t[3];
  std::memcpy(db1, d_r.m, sizeof db1);
  std::memcpy(db2, d_r.m + 3, sizeof db2);
  const float* db3 = d_r.m + 6;
  cross3(b2, db3, t);  // b3 = b1 x b2
  for (int c = 0; c < 3; ++c) db1[c] += t[c];
  cross3(db3, b1, t);
  for (int c = 0; c < 3; ++c) db2[c] += t[c];
  // b2 = u / n2
  float du[3];
  const float ud = dot3(g.u, db2) / (g.n2 * g.n2 * g.n2);
  for (int c = 0; c < 3; ++c) du[c] = db2[c] / g.n2 - g.u[c] * ud;
  // u = a2 - (b1 . a2) b1
  const float* a1 = six;
  const float* a2 = six + 3;
  const float dub1 = dot3(du, b1);
  for (int c = 0; c < 3; ++c) {
    d_six[3 + c] = du[c] - b1[c] * dub1;
    db1[c] += -dub1 * a2[c] - g.s * du[c];
  }
  // b1 = a1 / n1
  const float ad = dot3(a1, db1) / (g.n1 * g.n1 * g.n1);
  for (int c = 0; c < 3; ++c) d_six[c] = db1[c] / g.n1 - a1[c] * ad;
}

// The chain of one frame: per joint on a chain, its Gram-Schmidt, G and Q (G of the root is identity).
struct Chain {
  std::vector<GramSchmidt> gs;
  std::vector<Mat3> g;
  std::vector<float> q;  // [J][3]
};

void run_chain(const FkSkeleton& sk, const std::vector<char>& on_chain, const float* six, Chain& c) {
  const int j = static_cast<int>(sk.parents.size());
  c.gs.resize(j);
  c.g.resize(j);
  c.q.resize(3 * size_t(j));
  c.gs[0] = gram_schmidt(six);
  c.g[0] = Mat3{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  for (int a = 0; a < 3; ++a) c.q[a] = sk.offsets[a];
  for (int k = 1; k < j; ++k) {
    if (!on_chain[k]) continue;
    const int p = sk.parents[k];
    c.gs[k] = gram_schmidt(six + 6 * k);
    float step[3];
    apply(c.g[p], &sk.offsets[3 * k], step);
    for (int a = 0; a < 3; ++a) c.q[3 * k + a] = c.q[3 * p + a] + step[a];
    c.g[k] = p == 0 ? c.gs[k].r : mul(c.g[p], c.gs[k].r);
  }
}

}  // namespace

std::vector<char> joints_on_chains(const FkSkeleton& sk) {
  std::vector<char> on(sk.parents.size(), 0);
  for (int e : sk.end_effectors)
    for (int k = e; k >= 0 && !on[k]; k = sk.parents[k]) on[k] = 1;
  return on;
}

void fk_frame(const FkSkeleton& sk, const std::vector<char>& on_chain, const float* six, FkFrameOutput out) {
  thread_local Chain c;
  run_chain(sk, on_chain, six, c);
  const float* o0 = sk.offsets.data();
  for (size_t e = 0; e < sk.end_effectors.size(); ++e) {
    const float* q = &c.q[3 * size_t(sk.end_effectors[e])];
    float rel[3] = {q[0] - o0[0], q[1] - o0[1], q[2] - o0[2]}, r[3];
    apply(c.gs[0].r, rel, r);
    for (int a = 0; a < 3; ++a) {
      out.root_frame[3 * e + a] = q[a];
      out.rotated[3 * e + a] = o0[a] + r[a];
    }
  }
}

void fk_frame_adjoint(const FkSkeleton& sk, const std::vector<char>& on_chain, const float* six,
                      const float* d_root_frame, const float* d_rotated, float* d_six) {
  thread_local Chain c;
  thread_local std::vector<float> dq;
  thread_local std::vector<Mat3> dg;
  run_chain(sk, on_chain, six, c);
  const int j = static_cast<int>(sk.parents.size());
  dq.assign(3 * size_t(j), 0.0f);
  dg.assign(j, Mat3{});
  Mat3 d_r0{};
  const float* o0 = sk.offsets.data();
  for (size_t e = 0; e < sk.end_effectors.size(); ++e) {
    const int k = sk.end_effectors[e];
    const float* q = &c.q[3 * size_t(k)];
    const float* dr = d_rotated + 3 * e;
    for (int a = 0; a < 3; ++a) dq[3 * k + a] += d_root_frame[3 * e + a];
    apply_transposed_add(c.gs[0].r, dr, &dq[3 * k]);  // rotated = o0 + R0 (q - o0)
    for (int i = 0; i < 3; ++i)
      for (int a = 0; a < 3; ++a) d_r0.m[3 * i + a] += dr[i] * (q[a] - o0[a]);
  }
  std::fill_n(d_six, 6 * size_t(j), 0.0f);
  gram_schmidt_adjoint(c.gs[0], six, d_r0, d_six);
  for (int k = j - 1; k >= 1; --k) {
    if (!on_chain[k]) continue;
    const int p = sk.parents[k];
    const float* o = &sk.offsets[3 * k];
    for (int a = 0; a < 3; ++a) dq[3 * p + a] += dq[3 * k + a];
    Mat3 d_rk;
    if (p == 0) {
      d_rk = dg[k];  // G_k = R_k
    } else {
      const Mat3& gp = c.g[p];
      const Mat3& rk = c.gs[k].r;
      const Mat3& dgk = dg[k];
      for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 3; ++a) {
          // Q_k = Q_p + G_p o_k and G_k = G_p R_k: dG_p += dQ_k o_k^T + dG_k R_k^T
          float v = dq[3 * k + i] * o[a];
          for (int b = 0; b < 3; ++b) v += dgk.m[3 * i + b] * rk.m[3 * a + b];
          dg[p].m[3 * i + a] += v;
        }
      for (int i = 0; i < 3; ++i)  // dR_k = G_p^T dG_k
        for (int a = 0; a < 3; ++a)
          d_rk.m[3 * i + a] = gp.m[i] * dgk.m[a] + gp.m[3 + i] * dgk.m[3 + a] + gp.m[6 + i] * dgk.m[6 + a];
    }
    gram_schmidt_adjoint(c.gs[k], six + 6 * k, d_rk, d_six + 6 * k);
  }
}

}  // namespace p2m::retarget
