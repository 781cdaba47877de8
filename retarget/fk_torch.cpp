// Differentiable FK built from p2m::nn ops. Only the joints on a path to a listed end-effector are
// chained, and all joints' rotations come from one batched Gram-Schmidt.
#include "retarget/fk_torch.h"

#include <cassert>
#include <cmath>

#include "retarget/nn/ops.h"

namespace p2m::retarget {

nn::Tensor denormalise(const nn::Tensor& x, const nn::Tensor& mean, const nn::Tensor& std) {
  const int c = x.dim(1);
  assert(mean.numel() == c && std.numel() == c && "denormalise: statistics must have one entry per channel");
  return nn::add(nn::mul(x, nn::reshape(std, nn::Shape{1, c, 1})), nn::reshape(mean, nn::Shape{1, c, 1}));
}

nn::Tensor rotation_from_6d(const nn::Tensor& six) {
  nn::Tensor a1 = nn::slice(six, -1, 0, 3), a2 = nn::slice(six, -1, 3, 6);
  nn::Tensor b1 = nn::normalize(a1, -1);
  nn::Tensor b2 = nn::normalize(nn::sub(a2, nn::mul(nn::sum(nn::mul(b1, a2), -1, true), b1)), -1);
  nn::Tensor b3 = nn::cross(b1, b2);
  return nn::stack({b1, b2, b3}, six.rank() - 1);
}

EndEffectorPositions end_effector_positions(const nn::Tensor& features, const FkSkeleton& sk) {
  const int b = features.dim(0), t = features.dim(2), j = static_cast<int>(sk.parents.size()), n = b * t;
  assert(features.dim(1) == (j + 1) * 6 && "end_effector_positions: features must hold (J + 1) * 6 channels");
  // [B, S, 6, T] -> [B, T, S, 6]: one row of 6 per (frame, slot).
  nn::Tensor m = nn::permute(nn::reshape(features, nn::Shape{b, j + 1, 6, t}), {0, 3, 1, 2});
  nn::Tensor rot = rotation_from_6d(nn::reshape(nn::slice(m, 2, 0, j), nn::Shape{n, j, 6}));  // [N, J, 3, 3]
  nn::Tensor vel = nn::reshape(nn::slice(nn::slice(m, 2, j, j + 1), 3, 0, 3), nn::Shape{b, t, 3});

  std::vector<bool> needed(j, false);
  for (int e : sk.end_effectors)
    for (int k = e; k >= 0 && !needed[k]; k = sk.parents[k]) needed[k] = true;
  auto offset = [&](int k) {
    return nn::Tensor::from(nn::Shape{3, 1}, {sk.offsets[3 * k], sk.offsets[3 * k + 1], sk.offsets[3 * k + 2]});
  };
  // Root frame: the root's rotation is identity, so joints hanging from the root need no product.
  std::vector<nn::Tensor> g(j), q(j);  // g undefined = identity; q [N, 3, 1] or a constant [3, 1]
  q[0] = offset(0);
  for (int k = 1; k < j; ++k) {
    if (!needed[k]) continue;
    const int p = sk.parents[k];
    nn::Tensor r = nn::reshape(nn::slice(rot, 1, k, k + 1), nn::Shape{n, 3, 3});
    nn::Tensor step = g[p].defined() ? nn::matmul(g[p], offset(k)) : offset(k);
    q[k] = nn::add(q[p], step);
    g[k] = g[p].defined() ? nn::matmul(g[p], r) : r;
  }
  std::vector<nn::Tensor> picked;
  for (int e : sk.end_effectors) picked.push_back(nn::expand(q[e], nn::Shape{n, 3, 1}));
  nn::Tensor local = nn::reshape(nn::concat(picked, 2), nn::Shape{n, 3, static_cast<int>(picked.size())});  // [N, 3, E]
  // Global: p = offset_0 + R_0 (q - offset_0) + root translation (exclusive cumulative sum of v).
  nn::Tensor r0 = nn::reshape(nn::slice(rot, 1, 0, 1), nn::Shape{n, 3, 3});
  nn::Tensor rel = nn::sub(local, offset(0));
  nn::Tensor root = nn::reshape(nn::sub(nn::cumsum(vel, 1), vel), nn::Shape{n, 3, 1});
  nn::Tensor global = nn::add(nn::add(nn::matmul(r0, rel), offset(0)), root);
  const int e = static_cast<int>(picked.size());
  EndEffectorPositions out;
  out.root_frame = nn::reshape(nn::transpose(local, 1, 2), nn::Shape{b, t, e, 3});
  out.global = nn::reshape(nn::transpose(global, 1, 2), nn::Shape{b, t, e, 3});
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
