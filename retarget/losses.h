// The losses and the WGAN-GP critic terms of docs/method.md §5, on nn tensors.
// Each returns an unweighted scalar tensor; the weights live in LossWeights (config.h).
#pragma once

#include <functional>
#include <vector>

#include "retarget/config.h"
#include "retarget/fk_tensor.h"
#include "retarget/nn/rng.h"
#include "retarget/nn/tensor.h"

namespace p2m::retarget {

// One skeleton's constants for the losses. end_effectors of both sides are paired by index (by role,
// feet first); chain_lengths and reference_positions follow that order (see fk_tensor.h for helpers).
struct DomainInfo {
  FkSkeleton skeleton;
  nn::Tensor mean, std;                // [C] normalization statistics of this side's features
  std::vector<float> chain_lengths;    // h_e per end-effector
  std::vector<float> reference_positions;  // P0_e per end-effector, [E * 3] (dataset.h domain_info)
  // Per end-effector, how far above the ground it stands when planted in this side's own data (a foot's
  // sole, metrics.h foot_soles; 0 for the rest and when unknown): the ground terms measure feet from there.
  std::vector<float> soles;
};

// mean |a - b| over every element.
nn::Tensor l1_loss(const nn::Tensor& a, const nn::Tensor& b);

// mean over (B, T, E) of |(e_T - P0_T) / h_T - (e_S - P0_S) / h_S|^2 on root-frame positions [B, T, E, 3].
nn::Tensor ee_offset_loss(const nn::Tensor& target_root_frame, const DomainInfo& target,
                          const nn::Tensor& source_root_frame, const DomainInfo& source);

// mean over (B, T - 1, E) of |de_T / h_T - de_S / h_S|^2 on global positions [B, T, E, 3].
nn::Tensor ee_velocity_loss(const nn::Tensor& target_global, const DomainInfo& target,
                            const nn::Tensor& source_global, const DomainInfo& source);

// sum_{t, f} c_t |de_T,f| / h_T,f / sum c_t over feet f (indices into the end-effector list), with
// source contact labels `contacts` [B, T, F] (c_0 is ignored: no previous frame). 0 when no contact.
nn::Tensor contact_loss(const nn::Tensor& target_global, const DomainInfo& target, const nn::Tensor& contacts,
                        const std::vector<int>& feet);

// The grounded root's terms; `target_global` [B, T, E, 3] from the grounded FK (its up coordinate is the
// height above the target's ground), each foot's height taken above its sole: u_f = up_f - sole_f. Planted
// feet: sum_{t, f} c_t |u_f| / h_f / sum c_t with the source's labels (0 when no contact). Penetration:
// mean over (B, T, F) of max(0, -u_f) / h_f. Without soles the Fox's wrists, 0.05 H above its hind paws
// in all its poses, were pulled down to the hind paws' ground against the pose critic.
nn::Tensor ground_contact_loss(const nn::Tensor& target_global, const DomainInfo& target, const nn::Tensor& contacts,
                               const std::vector<int>& feet);
nn::Tensor penetration_loss(const nn::Tensor& target_global, const DomainInfo& target, const std::vector<int>& feet);

// mean over (B, channels, T) of (y - x)^2 in normalized units on the root's orientation (slot 0) and the
// velocity slot's displacement channels, all but `height_channel` (the grounded root's height; -1: none).
// The coupled statistics (docs/method.md §1) make equal normalized values mean "the target's root turns
// and travels as the source's, scaled by h_T / h_S"; this holds G's root residual to that. Plus the
// travel part: per window and displacement channel the squared mean error over the frames, times T, so
// that a constant speed bias (the whole root path's drift) costs T times what it costs per frame.
nn::Tensor root_loss(const nn::Tensor& target_normalized, const nn::Tensor& source_normalized, int height_channel);

// Critic objective: scale * (mean D(fake) - mean D(real)).
nn::Tensor critic_loss(const nn::Tensor& d_real, const nn::Tensor& d_fake, float scale);

// What one critic sample is: the pose discriminator scores frames, the motion discriminator windows.
enum class PenaltyUnit { kFrame, kWindow };

// WGAN-GP on interpolates of real and fake [B, C, T]: mean (|grad_x D(x~)| - 1)^2, differentiable with
// respect to the critic's parameters (double backward). kPerSample draws alpha per unit and takes the
// norm over the whole unit; kReleased draws one alpha and takes the norm along the slot axis only.
nn::Tensor gradient_penalty(const std::function<nn::Tensor(const nn::Tensor&)>& critic, const nn::Tensor& real,
                            const nn::Tensor& fake, GradientPenaltyForm form, PenaltyUnit unit, nn::Rng& rng,
                            float eps = 1e-12f);

}  // namespace p2m::retarget
