// Automatic pairing of a source and a target skeleton (docs/method.md §2): each chain's
// role from structure and rest pose, reduced skeletons that drop what has no counterpart (toes,
// fingers, face joints, an unmatched tail), and end-effectors matched by role.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis.h"
#include "engine/clip.h"
#include "engine/side_analysis.h"
#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::retarget {

// Roles and the analysis of a side are the engine's (engine/side_analysis.h).
using engine::kAllRoles;
using engine::Role;
using engine::role_from_name;
using engine::role_name;

using SideOptions = engine::SideOverrides;  // drop_joints, ee_map
struct PairingOptions {
  SideOptions source, target;
};

// A skeleton cut down to its paired chains, re-rooted at the first branching joint (a chain of
// single-child joints above it, e.g. glTF armature roots, is folded into the root's transform).
// The up axis of every reduced skeleton and reduced motion (ReducedSkeleton::to_canonical).
constexpr engine::UpAxis kReducedUp = engine::UpAxis::Y;

struct ReducedSkeleton {
  engine::Skeleton skeleton;       // canonical order: children sorted by Role
  std::vector<int> original_of;    // reduced joint -> original joint
  std::vector<int> reduced_of;     // original joint -> reduced joint, -1 when not kept
  std::vector<int> chain_continues;  // reduced joints for TopologyOptions::chain_continues
  // The reduced skeleton and its motions live in one canonical frame, Y-up, whatever the file's
  // up axis: features, statistics and the generator then see the same motion for a Z-up file as
  // for its Y-up twin. Units need no conversion: every quantity crossing sides is a ratio of
  // each side's own lengths (h_T / h_S, contacts and metrics in H).
  engine::UpAxis file_up = engine::UpAxis::Y;
  engine::Quat to_canonical() const;  // file frame -> canonical (Y-up) frame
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
  // The feet as joints of the original (file) skeleton, in `feet` order.
  std::vector<int> file_feet() const {
    std::vector<int> out;
    for (int f : feet) out.push_back(reduced.original_of[f]);
    return out;
  }
};

struct Pairing {
  SidePairing source, target;
  std::vector<Role> ee_roles;    // matched end-effectors, feet first (hind, then front)
  std::vector<Role> foot_roles;  // the roles that touch the ground on both sides
  int final_slots = 0;           // what both topologies pool to
  // Slots at each pooling level (layer inputs, then the final count); not kept in model files.
  std::vector<int> source_level_slots, target_level_slots;
  std::string description;       // human-readable, several lines
  double target_over_source_h() const { return target.leg_length / source.leg_length; }
};

// Pairs two creatures, each given by all its clips or pose files (of one skeleton per side; files
// without frames count by their rest pose). Each side is analyzed over all its files together
// (engine::analyze_side). On failure the message names the file whose chains cannot be matched
// and lists those chains.
Result<Pairing> pair_skeletons(const std::vector<engine::Clip>& source, const std::vector<engine::Clip>& target,
                               const PairingOptions& options = {});
// One clip per side, named `*_name` in messages.
Result<Pairing> pair_skeletons(const engine::Skeleton& source, const engine::Motion& source_reference,
                               const engine::Skeleton& target, const engine::Motion& target_reference,
                               const PairingOptions& options = {}, const std::string& source_name = "source",
                               const std::string& target_name = "target");

// A motion of the original skeleton on its reduced skeleton: the root takes the world transform
// of the new root joint (turned into the canonical frame), kept joints their local transforms.
engine::Motion reduce_motion(const ReducedSkeleton& reduced, const engine::Skeleton& original,
                             const engine::Motion& motion);

// A motion of the side's skeleton in another frame brought into the frame the side was paired
// in: a Z-up clip in metres retargeted by a model trained on a Y-up clip in cm. The turn comes
// from the clip's own up axis (`known_up` when its format states it, engine::Clip::up, else
// engine::analyze_side's guess), the scale from its bone lengths against the reduced skeleton's.
// Unchanged when both already agree.
engine::Motion to_side_frame(const SidePairing& side, const engine::Skeleton& skeleton, const engine::Motion& motion,
                             std::optional<engine::UpAxis> known_up = std::nullopt);

}  // namespace p2m::retarget
