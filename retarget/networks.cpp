// Encoder, decoder, generator residual and the two discriminators, composed from p2m::nn ops.
#include "retarget/networks.h"

#include "engine/check.h"
#include <cmath>

#include "retarget/nn/init.h"
#include "retarget/nn/ops.h"

namespace p2m::retarget {
namespace {

// PyTorch's Linear default: weight and bias U(+-1/sqrt(fan_in)).
void linear_param(nn::ParamStore& store, const std::string& name, int in, int out, nn::Rng& rng, nn::Tensor* w,
                  nn::Tensor* b) {
  *w = store.add(name + ".weight", nn::Shape{out, in});
  *b = store.add(name + ".bias", nn::Shape{out});
  nn::kaiming_uniform_(*w, in, rng);
  nn::bias_uniform_(*b, in, rng);
}

}  // namespace

Encoder::Encoder(nn::ParamStore& store, const std::string& name, const TopologyPlan& plan, const ModelConfig& config,
                 nn::Rng& rng, int last_channels)
    : slope_(config.leaky_slope) {
  const int stride = config.temporal_scaling ? config.encoder_stride : 1;
  int c = config.input_channels;
  const int n = static_cast<int>(plan.layers.size());
  for (int l = 0; l < n; ++l) {
    const LayerPlan& lp = plan.layers[l];
    const int c_out = (l == n - 1 && last_channels > 0) ? last_channels : 2 * c;
    convs_.emplace_back(store, name + ".conv" + std::to_string(l), lp.neighbours, c, c_out, config.kernel_size, stride,
                        rng);
    pools_.emplace_back(lp.in_slots, c_out, lp.pool_groups);
    c = c_out;
  }
  latent_channels_ = c;
}

nn::Tensor Encoder::forward(const nn::Tensor& x) const {
  nn::Tensor h = x;
  for (size_t l = 0; l < convs_.size(); ++l) h = nn::leaky_relu(pools_[l].forward(convs_[l].forward(h)), slope_);
  return h;
}

Decoder::Decoder(nn::ParamStore& store, const std::string& name, const TopologyPlan& plan, const ModelConfig& config,
                 nn::Rng& rng)
    : upsample_(config.temporal_scaling), slope_(config.leaky_slope) {
  const int n = static_cast<int>(plan.layers.size());
  int c = config.input_channels << n;
  for (int l = n - 1, k = 0; l >= 0; --l, ++k) {
    const LayerPlan& lp = plan.layers[l];
    unpools_.emplace_back(lp.in_slots, c, lp.pool_groups);
    convs_.emplace_back(store, name + ".conv" + std::to_string(k), lp.neighbours, c, c / 2, config.kernel_size, 1, rng);
    c /= 2;
  }
}

nn::Tensor Decoder::forward(const nn::Tensor& z) const {
  nn::Tensor h = z;
  for (size_t k = 0; k < convs_.size(); ++k) {
    if (upsample_) h = nn::upsample2_linear(h);
    h = convs_[k].forward(unpools_[k].forward(h));
    if (k + 1 < convs_.size()) h = nn::leaky_relu(h, slope_);
  }
  return h;
}

nn::Tensor Generator::apply_residual(const nn::Tensor& net, const nn::Tensor& x) const {
  const int c_out = net.dim(1), c_in = x.dim(1);
  P2M_CHECK(c_out >= 12 && c_in >= 12 && net.dim(2) == x.dim(2), "Generator: need root + velocity slots on both sides");
  nn::Tensor root = nn::add(nn::mul_scalar(nn::slice(net, 1, 0, 6), scale_), nn::slice(x, 1, 0, 6));
  nn::Tensor vel = nn::add(nn::mul_scalar(nn::slice(net, 1, c_out - 6, c_out), scale_), nn::slice(x, 1, c_in - 6, c_in));
  return nn::concat({root, nn::slice(net, 1, 6, c_out - 6), vel}, 1);
}

std::pair<nn::Tensor, nn::Tensor> decode_together(const Generator& a, const nn::Tensor& za, const nn::Tensor& xa,
                                                  const Generator& b, const nn::Tensor& zb, const nn::Tensor& xb) {
  P2M_CHECK(&a.decoder() == &b.decoder(), "decode_together: the generators must share their decoder");
  P2M_CHECK(za.shape() == zb.shape(), "decode_together: latents of different shapes");
  const int n = za.dim(0);
  nn::Tensor both = a.decoder().forward(nn::concat({za, zb}, 0));
  return {a.apply_residual(nn::slice(both, 0, 0, n), xa), b.apply_residual(nn::slice(both, 0, n, 2 * n), xb)};
}

nn::Tensor Generator::forward(const nn::Tensor& x) const {
  return apply_residual(decoder_->forward(encoder_->forward(x)), x);
}

PoseDiscriminator::PoseDiscriminator(nn::ParamStore& store, const std::string& name, int slots,
                                     const ModelConfig& config, nn::Rng& rng)
    : slots_(slots), joints_(slots - 2), features_(config.pose_joint_features), head_scale_(config.pose_head_scale),
      slope_(config.leaky_slope) {
  P2M_CHECK(joints_ >= 1, "PoseDiscriminator: needs at least one joint besides the root and the velocity slot");
  const int f = features_, h = config.pose_whole_hidden;
  linear_param(store, name + ".feat1", config.input_channels, f, rng, &f1_w_, &f1_b_);
  linear_param(store, name + ".feat2", f, f, rng, &f2_w_, &f2_b_);
  heads_ = store.add(name + ".heads", nn::Shape{joints_, f});
  head_bias_ = store.add(name + ".head_bias", nn::Shape{joints_});
  nn::normal_(heads_, 0.0f, config.pose_head_init_std, rng);
  linear_param(store, name + ".whole1", f * joints_, h, rng, &w1_w_, &w1_b_);
  linear_param(store, name + ".whole2", h, h, rng, &w2_w_, &w2_b_);
  linear_param(store, name + ".whole3", h, 1, rng, &w3_w_, &w3_b_);
}

nn::Tensor PoseDiscriminator::forward(const nn::Tensor& x) const {
  const int b = x.dim(0), t = x.dim(2), c = x.dim(1) / slots_, j = joints_, f = features_;
  P2M_CHECK(x.dim(1) == slots_ * c, "PoseDiscriminator: channels must be slots * 6");
  // Frames become rows: [B, J_d, c, T] -> [B, T, J_d, c] -> [B T J_d, c].
  nn::Tensor p = nn::reshape(nn::slice(x, 1, c, (slots_ - 1) * c), nn::Shape{b, j, c, t});
  p = nn::reshape(nn::permute(p, {0, 3, 1, 2}), nn::Shape{b * t * j, c});
  // Fused Linear + bias + LeakyReLU (one pass, one tape node) and the per-joint heads as one dot per
  // (frame, joint) instead of a broadcast multiply and a sum.
  nn::Tensor feat = nn::linear_leaky_relu(p, f1_w_, f1_b_, slope_);
  feat = nn::linear_leaky_relu(feat, f2_w_, f2_b_, slope_);
  nn::Tensor each = nn::add(nn::group_dot(nn::reshape(feat, nn::Shape{b * t, j, f}), heads_), head_bias_);  // [B T, J_d]
  nn::Tensor whole = nn::linear_leaky_relu(nn::reshape(feat, nn::Shape{b * t, j * f}), w1_w_, w1_b_, slope_);
  whole = nn::linear_leaky_relu(whole, w2_w_, w2_b_, slope_);
  whole = nn::linear(whole, w3_w_, w3_b_);  // [B T, 1]
  return nn::reshape(nn::add(nn::mul_scalar(each, head_scale_), whole), nn::Shape{b, t, j});
}

}  // namespace p2m::retarget
