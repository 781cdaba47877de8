// Differentiable FK: the chain is one op over all frames (fk_frame.h: only the joints on a path to a
// listed end-effector are visited); the root translation and the rest are p2m::nn ops.
#include "retarget/fk_tensor.h"

#include "engine/check.h"
#include <cmath>
#include <memory>

#include "retarget/fk_frame.h"
#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"

namespace p2m::retarget {

nn::Tensor denormalize(const nn::Tensor& x, const nn::Tensor& mean, const nn::Tensor& std) {
  const int c = x.dim(1);
  P2M_CHECK(mean.numel() == c && std.numel() == c, "denormalize: statistics must have one entry per channel");
  return nn::add(nn::mul(x, nn::reshape(std, nn::Shape{1, c, 1})), nn::reshape(mean, nn::Shape{1, c, 1}));
}

nn::Tensor rotation_from_6d(const nn::Tensor& six) {
  nn::Tensor a1 = nn::slice(six, -1, 0, 3), a2 = nn::slice(six, -1, 3, 6);
  nn::Tensor b1 = nn::normalize(a1, -1);
  nn::Tensor b2 = nn::normalize(nn::sub(a2, nn::mul(nn::sum(nn::mul(b1, a2), -1, true), b1)), -1);
  nn::Tensor b3 = nn::cross(b1, b2);
  return nn::stack({b1, b2, b3}, six.rank() - 1);
}

namespace {

// Frame f = (batch b, time u) of features [B, C, T] starts at b * C * T + u; its channels are T apart.
inline int64_t frame_start(int64_t f, int c, int t) { return (f / t) * c * t + f % t; }

// [B, (J+1)*6, T] -> [B, T, 2E, 3]: per frame the end-effectors in the root frame (rows 0..E-1), then
// rotated by the root about offset_0 (rows E..2E-1). One op over all frames (fk_frame.h); its backward
// is computed directly, so it has no second derivative (the losses need none).
nn::Tensor chain_positions(const nn::Tensor& features, const FkSkeleton& sk) {
  const int b = features.dim(0), c = features.dim(1), t = features.dim(2);
  const int j = static_cast<int>(sk.parents.size()), e = static_cast<int>(sk.end_effectors.size());
  auto skeleton = std::make_shared<const FkSkeleton>(sk);
  auto on_chain = std::make_shared<const std::vector<char>>(joints_on_chains(sk));
  nn::Tensor out = nn::Tensor::empty(nn::Shape{b, t, 2 * e, 3});
  const float* pf = features.data();
  float* po = out.data();
  // A frame's 6D values are strided by T in the features: gathered into a small row first.
  nn::parallel_for(int64_t(b) * t, [&](int64_t f0, int64_t f1) {
    std::vector<float> six(6 * size_t(j));
    for (int64_t f = f0; f < f1; ++f) {
      const float* src = pf + frame_start(f, c, t);
      for (int k = 0; k < 6 * j; ++k) six[k] = src[int64_t(k) * t];
      float* dst = po + f * 6 * e;
      fk_frame(*skeleton, *on_chain, six.data(), FkFrameOutput{dst, dst + 3 * e});
    }
  }, 16);
  nn::Tensor values = features.detach();
  return nn::record(out, "fk_chain", {features}, [values, skeleton, on_chain, b, c, t, j, e](const nn::Tensor& g, const std::vector<bool>&) {
    P2M_NN_CHECK(!nn::grad_enabled(), "fk_chain", "has no second derivative (a graph of its gradient was asked for)");
    nn::Tensor d = nn::Tensor::zeros(values.shape());  // the velocity slot gets no gradient from here
    const float* pv = values.data();
    const float* pg = g.data();
    float* pd = d.data();
    nn::parallel_for(int64_t(b) * t, [&](int64_t f0, int64_t f1) {
      std::vector<float> six(6 * size_t(j)), d_six(6 * size_t(j));
      for (int64_t f = f0; f < f1; ++f) {
        const int64_t base = frame_start(f, c, t);
        for (int k = 0; k < 6 * j; ++k) six[k] = pv[base + int64_t(k) * t];
        const float* gf = pg + f * 6 * e;
        fk_frame_adjoint(*skeleton, *on_chain, six.data(), gf, gf + 3 * e, d_six.data());
        for (int k = 0; k < 6 * j; ++k) pd[base + int64_t(k) * t] = d_six[k];
      }
    }, 16);
    return std::vector<nn::Tensor>{d};
  });
}

}  // namespace

EndEffectorPositions end_effector_positions(const nn::Tensor& features, const FkSkeleton& sk) {
  const int b = features.dim(0), t = features.dim(2), j = static_cast<int>(sk.parents.size());
  const int e = static_cast<int>(sk.end_effectors.size());
  P2M_CHECK(features.dim(1) == (j + 1) * 6, "end_effector_positions: features must hold (J + 1) * 6 channels");
  nn::Tensor both = chain_positions(features, sk);
  // Root translation at frame t: the velocity slot summed over frames before t.
  nn::Tensor vel = nn::permute(nn::slice(features, 1, 6 * j, 6 * j + 3), {0, 2, 1});  // [B, T, 3]
  nn::Tensor summed = nn::sub(nn::cumsum(vel, 1), vel);
  if (sk.up_axis >= 0) {
    // Up: the height itself, less the root offset the chain already carries.
    std::vector<float> keep(3, 1.0f), take(3, 0.0f), shift(3, 0.0f);
    keep[sk.up_axis] = 0.0f;
    take[sk.up_axis] = 1.0f;
    shift[sk.up_axis] = -sk.offsets[sk.up_axis];
    const nn::Shape s3{1, 1, 3};
    summed = nn::add(nn::add(nn::mul(summed, nn::Tensor::from(s3, keep)), nn::mul(vel, nn::Tensor::from(s3, take))),
                     nn::Tensor::from(s3, shift));
  }
  nn::Tensor root = nn::reshape(summed, nn::Shape{b, t, 1, 3});
  EndEffectorPositions out;
  out.root_frame = nn::slice(both, 2, 0, e);
  if (sk.root_frame.empty()) {
    out.global = nn::add(nn::slice(both, 2, e, 2 * e), root);
    return out;
  }
  // With a body frame: q = C (p_rf - offset_0) in the canonical frame, then the slot's rotation D applied
  // (global = offset_0 + D q + root), as nn ops so both are differentiated.
  const nn::Tensor offset0 = nn::Tensor::from(nn::Shape{1, 1, 1, 3}, {sk.offsets[0], sk.offsets[1], sk.offsets[2]});
  // Frames flattened to N = B T (tensors hold at most 4 dimensions).
  const int n = b * t;
  const nn::Tensor c = nn::Tensor::from(nn::Shape{1, 1, 3, 3}, sk.root_frame);
  nn::Tensor rel = nn::reshape(nn::sub(out.root_frame, offset0), nn::Shape{n, e, 1, 3});
  nn::Tensor q = nn::sum(nn::mul(c, rel), -1);  // [N, E, 3]: row r of C dotted with the offset
  out.root_frame = nn::add(nn::reshape(q, nn::Shape{b, t, e, 3}), offset0);
  nn::Tensor six = nn::permute(nn::slice(features, 1, 0, 6), {0, 2, 1});        // [B, T, 6]
  nn::Tensor d = nn::reshape(rotation_from_6d(six), nn::Shape{n, 1, 3, 3});     // rows of D
  nn::Tensor turned = nn::sum(nn::mul(d, nn::reshape(q, nn::Shape{n, e, 1, 3})), -1);
  out.global = nn::add(nn::add(nn::reshape(turned, nn::Shape{b, t, e, 3}), offset0), root);
  return out;
}

std::vector<float> rest_positions(const FkSkeleton& sk) {
  const int j = static_cast<int>(sk.parents.size());
  std::vector<double> p(3 * j, 0.0);
  for (int k = 0; k < j; ++k)
    for (int a = 0; a < 3; ++a) p[3 * k + a] = sk.offsets[3 * k + a] + (k > 0 ? p[3 * sk.parents[k] + a] : 0.0);
  std::vector<float> out;
  for (int e : sk.end_effectors)
    for (int a = 0; a < 3; ++a) out.push_back(static_cast<float>(p[3 * e + a]));
  return out;
}

std::vector<float> chain_lengths(const FkSkeleton& sk) {
  std::vector<float> out;
  for (int e : sk.end_effectors) {
    double h = 0.0;
    for (int k = sk.parents[e]; k > 0; k = sk.parents[k])
      h += std::sqrt(double(sk.offsets[3 * k]) * sk.offsets[3 * k] + double(sk.offsets[3 * k + 1]) * sk.offsets[3 * k + 1] +
                     double(sk.offsets[3 * k + 2]) * sk.offsets[3 * k + 2]);
    out.push_back(static_cast<float>(h));
  }
  return out;
}

}  // namespace p2m::retarget
