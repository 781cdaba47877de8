// Loss terms as compositions of nn ops; the end-effector terms work in units of chain length so that
// creatures of different sizes compare.
#include "retarget/losses.h"

#include "engine/check.h"
#include "retarget/features.h"

#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"

namespace p2m::retarget {
namespace {

// [1, 1, E, 1] of 1 / h_e.
nn::Tensor inverse_lengths(const DomainInfo& d) {
  std::vector<float> inv;
  for (float h : d.chain_lengths) inv.push_back(h > 0 ? 1.0f / h : 1.0f);
  return nn::Tensor::from(nn::Shape{1, 1, static_cast<int>(inv.size()), 1}, inv);
}

nn::Tensor reference(const DomainInfo& d) {
  return nn::Tensor::from(nn::Shape{1, 1, static_cast<int>(d.reference_positions.size() / 3), 3}, d.reference_positions);
}

nn::Tensor frame_delta(const nn::Tensor& p) {
  const int t = p.dim(1);
  return nn::sub(nn::slice(p, 1, 1, t), nn::slice(p, 1, 0, t - 1));
}

}  // namespace

nn::Tensor l1_loss(const nn::Tensor& a, const nn::Tensor& b) { return nn::mean(nn::abs(nn::sub(a, b))); }

nn::Tensor ee_offset_loss(const nn::Tensor& target_root_frame, const DomainInfo& target,
                          const nn::Tensor& source_root_frame, const DomainInfo& source) {
  nn::Tensor t = nn::mul(nn::sub(target_root_frame, reference(target)), inverse_lengths(target));
  nn::Tensor s = nn::mul(nn::sub(source_root_frame, reference(source)), inverse_lengths(source));
  return nn::mean(nn::sum(nn::square(nn::sub(t, s)), -1));
}

nn::Tensor ee_velocity_loss(const nn::Tensor& target_global, const DomainInfo& target,
                            const nn::Tensor& source_global, const DomainInfo& source) {
  nn::Tensor t = nn::mul(frame_delta(target_global), inverse_lengths(target));
  nn::Tensor s = nn::mul(frame_delta(source_global), inverse_lengths(source));
  return nn::mean(nn::sum(nn::square(nn::sub(t, s)), -1));
}

nn::Tensor contact_loss(const nn::Tensor& target_global, const DomainInfo& target, const nn::Tensor& contacts,
                        const std::vector<int>& feet) {
  const int b = target_global.dim(0), t = target_global.dim(1), f = static_cast<int>(feet.size());
  (void)b;
  P2M_CHECK(contacts.dim(0) == b && contacts.dim(1) == t && contacts.dim(2) == f, "contact_loss: labels [B, T, F]");
  nn::Tensor feet_pos = nn::index_select(target_global, 2, feet);  // [B, T, F, 3]
  std::vector<float> inv;
  for (int k : feet) inv.push_back(target.chain_lengths[k] > 0 ? 1.0f / target.chain_lengths[k] : 1.0f);
  nn::Tensor speed = nn::mul(nn::norm(frame_delta(feet_pos), -1, false, 1e-12f),
                             nn::Tensor::from(nn::Shape{1, 1, f}, inv));  // [B, T-1, F]
  nn::Tensor c = nn::slice(contacts.detach(), 1, 1, t);
  double total = 0.0;
  const float* pc = c.data();
  for (int64_t i = 0; i < c.numel(); ++i) total += pc[i];
  if (total <= 0.0) return nn::Tensor::scalar(0.0f);
  return nn::mul_scalar(nn::sum(nn::mul(speed, c)), static_cast<float>(1.0 / total));
}

namespace {

// [B, T, F] of each foot's height above its sole / h_f.
nn::Tensor foot_heights(const nn::Tensor& target_global, const DomainInfo& target, const std::vector<int>& feet) {
  const int up = target.skeleton.up_axis;
  P2M_CHECK(up >= 0, "the ground losses need the grounded FK (DomainInfo::skeleton.up_axis >= 0)");
  const int f = static_cast<int>(feet.size());
  nn::Tensor y = nn::slice(nn::index_select(target_global, 2, feet), 3, up, up + 1);  // [B, T, F, 1]
  std::vector<float> inv, sole;
  for (int k : feet) {
    inv.push_back(target.chain_lengths[k] > 0 ? 1.0f / target.chain_lengths[k] : 1.0f);
    sole.push_back(static_cast<size_t>(k) < target.soles.size() ? target.soles[k] : 0.0f);
  }
  const nn::Tensor above = nn::sub(nn::reshape(y, nn::Shape{y.dim(0), y.dim(1), f}), nn::Tensor::from(nn::Shape{1, 1, f}, sole));
  return nn::mul(above, nn::Tensor::from(nn::Shape{1, 1, f}, inv));
}

}  // namespace

nn::Tensor ground_contact_loss(const nn::Tensor& target_global, const DomainInfo& target, const nn::Tensor& contacts,
                               const std::vector<int>& feet) {
  nn::Tensor c = contacts.detach();
  double total = 0.0;
  for (int64_t i = 0; i < c.numel(); ++i) total += c.data()[i];
  if (total <= 0.0) return nn::Tensor::scalar(0.0f);
  return nn::mul_scalar(nn::sum(nn::mul(nn::abs(foot_heights(target_global, target, feet)), c)),
                        static_cast<float>(1.0 / total));
}

nn::Tensor penetration_loss(const nn::Tensor& target_global, const DomainInfo& target, const std::vector<int>& feet) {
  return nn::mean(nn::leaky_relu(nn::neg(foot_heights(target_global, target, feet)), 0.0f));
}

nn::Tensor root_loss(const nn::Tensor& y, const nn::Tensor& x, int height_channel) {
  const int cy = y.dim(1), cx = x.dim(1);
  P2M_CHECK(y.rank() == 3 && x.rank() == 3 && y.dim(0) == x.dim(0) && y.dim(2) == x.dim(2) && cy >= 12 && cx >= 12,
            "root_loss: [B, C, T] features of both sides, each with a root and a velocity slot");
  const int batch = y.dim(0), frames = y.dim(2);
  nn::Tensor per_frame = nn::sum(nn::square(nn::sub(nn::slice(y, 1, 0, kChannelsPerSlot), nn::slice(x, 1, 0, kChannelsPerSlot))));
  nn::Tensor travel = nn::Tensor::scalar(0.0f);
  int displacements = 0;
  for (int c = 0; c < 3; ++c) {
    if (c == height_channel) continue;
    const int ty = cy - kChannelsPerSlot + c, tx = cx - kChannelsPerSlot + c;
    const nn::Tensor error = nn::sub(nn::slice(y, 1, ty, ty + 1), nn::slice(x, 1, tx, tx + 1));  // [B, 1, T]
    per_frame = nn::add(per_frame, nn::sum(nn::square(error)));
    travel = nn::add(travel, nn::sum(nn::square(nn::mean(error, 2))));
    ++displacements;
  }
  const int channels = kChannelsPerSlot + displacements;  // the root slot and the displacements
  per_frame = nn::mul_scalar(per_frame, 1.0f / static_cast<float>(static_cast<int64_t>(channels) * batch * frames));
  // The window's mean displacement error, times T: frame noise of variance s^2 costs s^2 here as in
  // the per-frame part, but a bias b costs T b^2, and a bias is what makes a root path drift.
  travel = nn::mul_scalar(travel, static_cast<float>(frames) / static_cast<float>(displacements * batch));
  return nn::add(per_frame, travel);
}

nn::Tensor critic_loss(const nn::Tensor& d_real, const nn::Tensor& d_fake, float scale) {
  return nn::mul_scalar(nn::sub(nn::mean(d_fake), nn::mean(d_real)), scale);
}

nn::Tensor gradient_penalty(const std::function<nn::Tensor(const nn::Tensor&)>& critic, const nn::Tensor& real,
                            const nn::Tensor& fake, GradientPenaltyForm form, PenaltyUnit unit, nn::Rng& rng,
                            float eps) {
  P2M_CHECK(real.shape() == fake.shape() && real.rank() == 3, "gradient_penalty: real and fake [B, C, T]");
  const int b = real.dim(0), c = real.dim(1), t = real.dim(2);
  nn::Tensor alpha;
  if (form == GradientPenaltyForm::kReleased) {
    alpha = nn::Tensor::scalar(rng.uniform());
  } else if (unit == PenaltyUnit::kFrame) {
    alpha = nn::Tensor::empty(nn::Shape{b, 1, t});
    for (int64_t i = 0; i < alpha.numel(); ++i) alpha.data()[i] = rng.uniform();
  } else {
    alpha = nn::Tensor::empty(nn::Shape{b, 1, 1});
    for (int64_t i = 0; i < alpha.numel(); ++i) alpha.data()[i] = rng.uniform();
  }
  nn::Tensor r = real.detach(), f = fake.detach();
  nn::Tensor x;
  {
    nn::NoGradGuard no_grad;  // the interpolate is a fresh leaf
    x = nn::add(f, nn::mul(alpha, nn::sub(r, f)));
  }
  x.set_requires_grad(true);
  nn::Tensor g = nn::grad({nn::sum(critic(x))}, {x}, true)[0];
  nn::Tensor n;
  if (form == GradientPenaltyForm::kReleased)
    n = nn::norm(nn::reshape(g, nn::Shape{b, c / 6, 6, t}), 1, false, eps);  // along the slot axis
  else if (unit == PenaltyUnit::kFrame)
    n = nn::norm(g, 1, false, eps);  // [B, T]: one frame's whole pose
  else
    n = nn::norm(nn::reshape(g, nn::Shape{b, c * t}), 1, false, eps);  // [B]: one window
  return nn::mean(nn::square(nn::add_scalar(n, -1.0f)));
}

}  // namespace p2m::retarget
