// One analysis of a side of a pairing (one creature): chains, limbs with their roles, feet, head,
// tail, up and forward axes, units and height, judged over ALL the clips and pose files given for
// that side together, so that a sitting stretch, a drooping tail, a raised paw or one odd clip does
// not change the answer. `p2m inspect`, the pairing, the metrics and the studio all read this.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/math.h"
#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"
#include "engine/up_axis.h"

namespace p2m::engine {

// A chain of joints from a start joint (the root or a joint of degree > 2, exclusive) down to
// a leaf or the next branching joint (inclusive). Joint indices in parent-to-child order.
struct Chain {
  int start = 0;              // the joint the chain hangs from
  std::vector<int> joints;    // members, parent to child
  bool ends_at_leaf = false;
};

// Chain roles; also the canonical child order of a reduced skeleton (retarget/pairing.h).
enum class Role { kSpine, kHead, kFrontLeft, kFrontRight, kHindLeft, kHindRight, kTail };
constexpr Role kAllRoles[] = {Role::kSpine,    Role::kHead,      Role::kFrontLeft, Role::kFrontRight,
                              Role::kHindLeft, Role::kHindRight, Role::kTail};
const char* role_name(Role role);
bool role_from_name(const std::string& name, Role* out);  // "hind-left", "head", "tail", ...

// One file of a side: a clip or a pose source. All files of a side share one skeleton.
struct SideFile {
  const Skeleton* skeleton = nullptr;
  const Motion* motion = nullptr;  // may have no frames (then the rest pose stands in)
  std::string file;                // for messages
  // The file format fixes the up axis (glTF is +Y up): then it is taken, not guessed.
  std::optional<UpAxis> known_up;
};

// The user's corrections to a side: dropped subtrees and chain ends by role.
struct SideOverrides {
  std::vector<std::string> drop_joints;             // each drops its whole subtree
  std::vector<std::pair<Role, std::string>> ee_map;  // the end of a role's chain is this joint
};

struct SideAnalysis {
  std::string file;        // names the side in messages: "a.bvh" or "a.bvh (and 7 more files)"
  // Frame.
  UpAxis up = UpAxis::Y;
  Vec3 forward{1, 0, 0};   // horizontal unit vector from the tail end toward the head
  std::string units_guess;  // "cm", "m", "mm" or "unknown"
  double metres_per_unit = 1.0;
  // Structure (indices into the original skeleton).
  std::vector<Chain> chains;
  std::vector<int> end_effectors;  // leaves other than the root
  std::vector<bool> kept;          // false for joints the overrides drop
  int body_root = 0;               // the first branching joint: joints above it fold into it
  std::vector<int> spine;          // the body root's child .. the chest, may be empty
  std::map<Role, std::vector<int>> limbs;  // every non-spine role found, top to end
  bool front_on_ground = false;    // a quadruped: the front limbs carry weight too
  Status roles;                    // ok, or why no roles exist (names the file, lists the chains)
  // Measures.
  std::vector<int> feet;              // hind left, hind right, then front left, right when on ground
  std::vector<double> chain_length;   // per joint: bone lengths from the body root to its parent (h)
  double height = 0;                  // H = h(hind foot, the shorter) + h(head)
  double rest_extent = 0;             // largest dimension of the reference pose's bounding box
  bool has_roles() const { return roles.is_ok(); }
};

// Analyzes one side. Fails only on bad input (no files, files of different skeletons, an override
// naming no joint); a skeleton without roles (a crab, a single chain) is analyzed with `roles`
// holding the refusal.
Result<SideAnalysis> analyze_side(const std::vector<SideFile>& files, const SideOverrides& overrides = {});

}  // namespace p2m::engine
