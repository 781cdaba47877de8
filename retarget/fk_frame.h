// Forward kinematics of one frame's end-effectors from 6D rotations, and its exact adjoint, on plain
// floats. fk_tensor.cpp runs them over every frame as one differentiable op: a per-joint chain built
// from tape ops costs ~10 ops and a full-size gradient per joint, this costs one pass.
#pragma once

#include <vector>

namespace p2m::retarget {

struct FkSkeleton;

// The joints on a path from the root to some end-effector (the only ones the chain visits).
std::vector<char> joints_on_chains(const FkSkeleton& skeleton);

// six: [J][6] (a1, a2 of each joint); rotation rows b1 = a1/|a1|, b2 = the normalized part of a2
// orthogonal to b1, b3 = b1 x b2 (norms with +1e-12 under the root, as nn::normalize).
// root_frame: [E][3] positions with the root rotation identity (the root joint at offset_0);
// rotated: [E][3] the same with the root rotation applied about offset_0: offset_0 + R_0 (p - offset_0).
struct FkFrameOutput {
  float* root_frame;
  float* rotated;
};
void fk_frame(const FkSkeleton& skeleton, const std::vector<char>& on_chain, const float* six, FkFrameOutput out);

// The adjoint: d_six [J][6] (overwritten) from the gradients of both outputs ([E][3] each).
void fk_frame_adjoint(const FkSkeleton& skeleton, const std::vector<char>& on_chain, const float* six,
                      const float* d_root_frame, const float* d_rotated, float* d_six);

}  // namespace p2m::retarget
