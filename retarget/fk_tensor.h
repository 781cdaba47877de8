// Differentiable forward kinematics on feature tensors [B, (J+1) * 6, T] (docs/method.md §1 and §5):
// denormalize, 6D -> rotation by Gram-Schmidt, chain the joints, root translation from the velocity slot.
#pragma once

#include <vector>

#include "retarget/nn/tensor.h"

namespace p2m::retarget {

// One skeleton as the losses see it; joint indices exclude the velocity node.
struct FkSkeleton {
  std::vector<int> parents;         // [J], parents[0] == -1, parents before children
  std::vector<float> offsets;       // [J * 3] rest offsets from the parent, file units
  std::vector<int> end_effectors;   // joints whose positions the losses use, in role order
  // >= 0: the velocity slot's channel `up_axis` is the root's height above the ground (features.h
  // RootAnchor), and global positions are measured from the ground; -1: every channel is integrated.
  int up_axis = -1;
  // The body frame C (features.h RootAnchor), row-major 3x3; empty: identity. Slot 0 then holds
  // R_root C^-1: FK applies C before it, and the root-frame positions are in the canonical body frame.
  std::vector<float> root_frame;
};

// Positions of the end-effectors, [B, T, E, 3].
struct EndEffectorPositions {
  nn::Tensor root_frame;  // root rotation identity, no root translation (p_root = offset_0)
  nn::Tensor global;      // root rotation and the accumulated root translation applied
};

// x * std + mean per channel; mean and std are [C].
nn::Tensor denormalize(const nn::Tensor& x, const nn::Tensor& mean, const nn::Tensor& std);

// [N, 6] -> [N, 3, 3] with rows b1, b2, b3 (b1 = a1/|a1|, b2 = normalize(a2 - (b1.a2) b1), b3 = b1 x b2).
nn::Tensor rotation_from_6d(const nn::Tensor& six);

// FK of the listed end-effectors from denormalized features. The root translation at frame t is the
// sum of the velocity slot over frames < t (v[t] = p[t+1] - p[t]), so frame 0 sits at offset_0; with a
// grounded root (up_axis >= 0) the root's up coordinate is the height channel itself, so `global`'s up
// coordinate is the height above the ground.
EndEffectorPositions end_effector_positions(const nn::Tensor& features, const FkSkeleton& skeleton);

// Rest-pose position of each listed end-effector (all rotations identity), [E * 3].
std::vector<float> rest_positions(const FkSkeleton& skeleton);
// Per end-effector: the sum of bone lengths from the root down to it, counting neither the root's
// offset nor the end-effector's own (docs/method.md §2 "chain_lengths").
std::vector<float> chain_lengths(const FkSkeleton& skeleton);

}  // namespace p2m::retarget
