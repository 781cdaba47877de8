// Automatic pairing of a source and a target skeleton (docs/method.md §2): each chain's
// role from structure and rest pose, reduced skeletons that drop what has no counterpart (toes,
// fingers, face joints, an unmatched tail), and end-effectors matched by role.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/analysis.h"
#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::retarget {

// Chain roles; also the canonical child order of a reduced skeleton, so both sides' chains, and
// so their pooled slots, come out in the same order.
enum class Role { kSpine, kHead, kFrontLeft, kFrontRight, kHindLeft, kHindRight, kTail };
const char* role_name(Role role);
bool role_from_name(const std::string& name, Role* out);  // "hind-left", "head", "tail", ...

struct SideOptions {
  std::vector<std::string> drop_joints;             // each drops its whole subtree
  std::vector<std::pair<Role, std::string>> ee_map;  // the end of a role's chain is this joint
};
struct PairingOptions {
  SideOptions source, target;
};

// A skeleton cut down to its paired chains, re-rooted at the first branching joint (a chain of
// single-child joints above it, e.g. glTF armature roots, is folded into the root's transform).
struct ReducedSkeleton {
  engine::Skeleton skeleton;       // canonical order: children sorted by Role
  std::vector<int> original_of;    // reduced joint -> original joint
  std::vector<int> reduced_of;     // original joint -> reduced joint, -1 when not kept
  std::vector<int> chain_continues;  // reduced joints for TopologyOptions::chain_continues
  // Parents for plan_topology: the reduced parents plus the velocity node (parent 0).
  std::vector<int> topology_parents() const;
};

struct RoleChain {
  Role role = Role::kSpine;
  std::vector<int> joints;  // reduced joints, top to end
};

struct SidePairing {
  std::string source;      // the file, for messages
  ReducedSkeleton reduced;
  engine::UpAxis up = engine::UpAxis::Y;
  std::vector<RoleChain> chains;   // in Role order; kSpine may be empty (limbs at the root)
  std::vector<int> end_effectors;  // reduced joints, one per Pairing::ee_roles entry
  std::vector<int> feet;           // reduced joints, one per Pairing::foot_roles entry
  std::vector<double> chain_lengths;  // h per end-effector: bone lengths from the root (docs/method.md §2)
  double height = 0;                  // H = h(foot) + h(head)
  double leg_length = 0;              // mean h of the hind feet: the h of h_T / h_S
  std::vector<std::string> dropped;   // original joint names not kept
};

struct Pairing {
  SidePairing source, target;
  std::vector<Role> ee_roles;    // matched end-effectors, feet first (hind, then front)
  std::vector<Role> foot_roles;  // the roles that touch the ground on both sides
  int final_slots = 0;           // what both topologies pool to
  std::string description;       // human-readable, several lines
  double target_over_source_h() const { return target.leg_length / source.leg_length; }
};

// Pairs two skeletons; `*_reference` gives the pose (first frame) and motion used to find the
// ground, the feet and the axes. On failure the message says which chains differ.
Result<Pairing> pair_skeletons(const engine::Skeleton& source, const engine::Motion& source_reference,
                               const engine::Skeleton& target, const engine::Motion& target_reference,
                               const PairingOptions& options = {}, const std::string& source_name = "source",
                               const std::string& target_name = "target");

// A motion of the original skeleton on its reduced skeleton: the root takes the world transform
// of the new root joint, kept joints their local transforms.
engine::Motion reduce_motion(const ReducedSkeleton& reduced, const engine::Skeleton& original,
                             const engine::Motion& motion);

}  // namespace p2m::retarget
