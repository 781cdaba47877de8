// Skeleton: an immutable joint hierarchy, parents before children, built once from a
// validated SkeletonDesc. BVH channel layouts are kept so files round-trip faithfully, and
// End Sites are kept as leaf joints because they are the end-effectors.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/math.h"
#include "engine/status.h"

namespace p2m::engine {

constexpr int kMaxJoints = 1024;

enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
inline constexpr int kChannelCount = static_cast<int>(Channel::Zrotation) + 1;  // keep Zrotation last
const char* channel_name(Channel c);
bool channel_from_name(const std::string& name, Channel* out);
inline bool is_position(Channel c) { return c <= Channel::Zposition; }
inline int channel_axis(Channel c) { return static_cast<int>(c) % 3; }

// The editable description a reader produces. Skeleton::build validates it.
struct SkeletonDesc {
  std::vector<std::string> names;
  std::vector<int> parents;            // -1 for the root only; parents[j] < j
  std::vector<Vec3> rest_offsets;      // translation from the parent, file units
  std::vector<Quat> rest_rotations;    // local rest rotation (glTF); empty means identity
  std::vector<std::vector<Channel>> channels;  // per joint in file order; empty for End Sites
  std::vector<bool> end_site;          // BVH "End Site" leaves
};

class Skeleton {
 public:
  Skeleton() = default;
  // Checks sizes, parent order, unique non-empty names, finite offsets, channel sanity.
  static Result<Skeleton> build(SkeletonDesc desc, const std::string& source = "skeleton");

  int joint_count() const { return static_cast<int>(d_.names.size()); }
  const std::string& name(int j) const { return d_.names[j]; }
  const std::vector<std::string>& names() const { return d_.names; }
  int parent(int j) const { return d_.parents[j]; }
  const std::vector<int>& parents() const { return d_.parents; }
  Vec3 rest_offset(int j) const { return d_.rest_offsets[j]; }
  Quat rest_rotation(int j) const { return d_.rest_rotations[j]; }
  const std::vector<Channel>& channels(int j) const { return d_.channels[j]; }
  bool is_end_site(int j) const { return d_.end_site[j]; }
  bool has_position_channels(int j) const;
  // The order in which this joint's rotation channels are listed (XYZ when it has none).
  EulerOrder rotation_order(int j) const { return rotation_orders_[j]; }
  const std::vector<int>& children(int j) const { return children_[j]; }
  bool is_leaf(int j) const { return children_[j].empty(); }
  int find(const std::string& name) const;  // -1 when absent
  const SkeletonDesc& desc() const { return d_; }

 private:
  SkeletonDesc d_;
  std::vector<std::vector<int>> children_;
  std::vector<EulerOrder> rotation_orders_;
};

// Joint sets as one flag per joint (indices out of range are the caller's to check):
// each of `joints` and every ancestor of one ...
std::vector<unsigned char> joints_and_ancestors(const Skeleton& skeleton, const std::vector<int>& joints);
// ... and every joint strictly below one of `joints` (its descendants, not itself).
std::vector<unsigned char> joints_below(const Skeleton& skeleton, const std::vector<int>& joints);

}  // namespace p2m::engine
