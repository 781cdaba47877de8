// The networks of the asymmetric CycleGAN (docs/method.md §4): skeleton-aware encoder and decoder,
// generators with the root/velocity residual, the per-frame pose discriminator and the motion
// discriminator. Every tensor is [B, slots * c, T]; slot 0 is the root, the last slot the velocity.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "retarget/config.h"
#include "retarget/skeleton_layers.h"
#include "retarget/topology.h"

namespace p2m::retarget {

// layers x (SkeletonConv c -> 2c, stride 2 -> SkeletonPool -> LeakyReLU). last_channels > 0 replaces
// the channel count of the last conv (the motion discriminator uses 1).
class Encoder {
 public:
  Encoder(nn::ParamStore& store, const std::string& name, const TopologyPlan& plan, const ModelConfig& config,
          nn::Rng& rng, int last_channels = 0);
  nn::Tensor forward(const nn::Tensor& x) const;  // [B, S0 * 6, T] -> [B, S_final * c_last, T / 4]
  int latent_channels() const { return latent_channels_; }  // per final slot

 private:
  std::vector<SkeletonConv> convs_;
  std::vector<SkeletonPool> pools_;
  float slope_ = 0.2f;
  int latent_channels_ = 0;
};

// The mirror: layers x (linear x2 upsampling -> SkeletonUnpool -> SkeletonConv halving channels,
// stride 1 -> LeakyReLU except after the last).
class Decoder {
 public:
  Decoder(nn::ParamStore& store, const std::string& name, const TopologyPlan& plan, const ModelConfig& config,
          nn::Rng& rng);
  nn::Tensor forward(const nn::Tensor& z) const;  // [B, S_final * c_latent, T / 4] -> [B, S0 * 6, T]

 private:
  std::vector<SkeletonUnpool> unpools_;
  std::vector<SkeletonConv> convs_;
  bool upsample_ = true;
  float slope_ = 0.2f;
};

// Decoder(Encoder(x)) with the root orientation and velocity slots as residuals of the input's:
// out slot 0 = scale * net + x slot 0, out last slot = scale * net + x last slot (normalized space).
class Generator {
 public:
  Generator(std::shared_ptr<const Encoder> encoder, std::shared_ptr<const Decoder> decoder, float residual_scale)
      : encoder_(std::move(encoder)), decoder_(std::move(decoder)), scale_(residual_scale) {}
  nn::Tensor forward(const nn::Tensor& x) const;
  // The decoder half on a latent z = encoder().forward(x): generators sharing an encoder (G and AE both
  // start with Enc_S) encode x once, and its weight gradients are taken once for both.
  nn::Tensor decode(const nn::Tensor& z, const nn::Tensor& x) const { return apply_residual(decoder_->forward(z), x); }
  // The residual step alone, on a decoder output `net` (exposed so it can be checked in isolation).
  nn::Tensor apply_residual(const nn::Tensor& net, const nn::Tensor& x) const;
  const Encoder& encoder() const { return *encoder_; }
  const Decoder& decoder() const { return *decoder_; }

 private:
  std::shared_ptr<const Encoder> encoder_;
  std::shared_ptr<const Decoder> decoder_;
  float scale_ = 0.1f;
};

// Two generators with one decoder (F = Enc_T + Dec_S and AE = Enc_S + Dec_S) on latents of one shape: a single
// decoder pass over both batches, each half then given its own generator's residual. The values of
// a.decode(za, xa) and b.decode(zb, xb); the decoder's weights are converted once and its weight gradient
// taken in one product instead of two.
std::pair<nn::Tensor, nn::Tensor> decode_together(const Generator& a, const nn::Tensor& za, const nn::Tensor& xa,
                                                  const Generator& b, const nn::Tensor& zb, const nn::Tensor& xb);

// Per frame, on joints 1..S-2 (J_d of them): a shared joint feature 6 -> 64 -> 64, one Linear(64 -> 1)
// head per joint and a whole-pose MLP 64 J_d -> 128 -> 128 -> 1; score per joint = 10 head_j + whole.
class PoseDiscriminator {
 public:
  PoseDiscriminator(nn::ParamStore& store, const std::string& name, int slots, const ModelConfig& config,
                    nn::Rng& rng);
  nn::Tensor forward(const nn::Tensor& x) const;  // [B, slots * 6, T] -> [B, T, J_d]
  int joints() const { return joints_; }

 private:
  int slots_ = 0, joints_ = 0, features_ = 64;
  float head_scale_ = 10.0f, slope_ = 0.2f;
  nn::Tensor f1_w_, f1_b_, f2_w_, f2_b_, heads_, head_bias_, w1_w_, w1_b_, w2_w_, w2_b_, w3_w_, w3_b_;
};

// Encoder_S with one channel per slot at its last conv: patch scores [B, S_final, T / 4].
class MotionDiscriminator {
 public:
  MotionDiscriminator(nn::ParamStore& store, const std::string& name, const TopologyPlan& plan,
                      const ModelConfig& config, nn::Rng& rng)
      : encoder_(store, name, plan, config, rng, config.motion_last_channels) {}
  nn::Tensor forward(const nn::Tensor& x) const { return encoder_.forward(x); }

 private:
  Encoder encoder_;
};

}  // namespace p2m::retarget
