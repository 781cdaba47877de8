// Pairing a source with a target creature: matching roles, reduced skeletons and motions.
// Role finding itself lives in pairing_roles.cpp.
#include "retarget/pairing.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "engine/kinematics.h"
#include "retarget/pairing_roles.h"
#include "retarget/topology.h"

namespace p2m::retarget {

using detail::kAllRoles;
using detail::SideRaw;
using engine::Skeleton;
using engine::Vec3;

namespace {

SidePairing build_side(const Skeleton& sk, const SideRaw& raw, const std::vector<Role>& roles,
                       const std::vector<Role>& foot_roles, const std::string& name) {
  const int n = sk.joint_count();
  SidePairing s;
  s.source = name;
  s.up = raw.up;
  // Role priority of every kept joint; a joint's subtree priority orders the children.
  std::vector<int> prio(n, 1000);
  std::vector<bool> keep(n, false);
  keep[raw.root] = true;
  const bool has_spine_roles = std::any_of(roles.begin(), roles.end(), [](Role r) {
    return r == Role::kHead || r == Role::kFrontLeft || r == Role::kFrontRight;
  });
  if (has_spine_roles)
    for (int j : raw.spine) {
      keep[j] = true;
      prio[j] = static_cast<int>(Role::kSpine);
    }
  for (Role r : roles) {
    for (int j : raw.limbs.at(r)) {
      keep[j] = true;
      prio[j] = static_cast<int>(r);
    }
  }
  std::vector<int> sub(prio);
  for (int j = n - 1; j > 0; --j)
    if (keep[j] && j != raw.root) sub[sk.parent(j)] = std::min(sub[sk.parent(j)], sub[j]);
  std::vector<std::vector<int>> kids(n);
  for (int j = 0; j < n; ++j)
    if (keep[j] && j != raw.root) kids[sk.parent(j)].push_back(j);
  for (auto& k : kids)
    std::sort(k.begin(), k.end(), [&](int a, int b) { return sub[a] < sub[b] || (sub[a] == sub[b] && a < b); });

  ReducedSkeleton& red = s.reduced;
  red.reduced_of.assign(n, -1);
  std::vector<int> stack{raw.root};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    red.reduced_of[j] = static_cast<int>(red.original_of.size());
    red.original_of.push_back(j);
    for (auto it = kids[j].rbegin(); it != kids[j].rend(); ++it) stack.push_back(*it);
  }
  const auto rest = engine::world_pose(sk, engine::Motion::rest_pose(sk), 0);
  engine::SkeletonDesc d;
  for (int r = 0; r < static_cast<int>(red.original_of.size()); ++r) {
    const int j = red.original_of[r];
    d.names.push_back(sk.name(j));
    d.parents.push_back(r == 0 ? -1 : red.reduced_of[sk.parent(j)]);
    d.rest_offsets.push_back(r == 0 ? rest.positions[j] : sk.rest_offset(j));
    d.rest_rotations.push_back(r == 0 ? rest.rotations[j] : sk.rest_rotation(j));
    auto ch = sk.channels(j);
    if (r == 0 && !ch.empty() && !sk.has_position_channels(j))
      ch.insert(ch.begin(), {engine::Channel::Xposition, engine::Channel::Yposition, engine::Channel::Zposition});
    d.channels.push_back(ch);
    d.end_site.push_back(sk.is_end_site(j));
  }
  for (int j = 0; j < n; ++j)
    if (!keep[j]) s.dropped.push_back(sk.name(j));
  auto built = Skeleton::build(d, name + " (reduced)");
  // Every piece comes from a valid skeleton, so this holds (a failure stops at Result's check).
  red.skeleton = *built;

  const auto to_reduced = [&](const std::vector<int>& js) {
    std::vector<int> out;
    for (int j : js) out.push_back(red.reduced_of[j]);
    return out;
  };
  if (has_spine_roles) {
    s.chains.push_back({Role::kSpine, to_reduced(raw.spine)});
    // Spine joints that branch before the chest (legs hanging from the spine) keep one chain.
    for (size_t i = 0; i + 1 < raw.spine.size(); ++i)
      if (kids[raw.spine[i]].size() > 1) red.chain_continues.push_back(red.reduced_of[raw.spine[i + 1]]);
  }
  for (Role r : kAllRoles)
    if (r != Role::kSpine && std::find(roles.begin(), roles.end(), r) != roles.end())
      s.chains.push_back({r, to_reduced(raw.limbs.at(r))});

  // h per joint: bone lengths from the root down to the joint's parent.
  const auto& rs = red.skeleton;
  std::vector<double> h(rs.joint_count(), 0.0), through(rs.joint_count(), 0.0);
  for (int j = 1; j < rs.joint_count(); ++j) {
    h[j] = through[rs.parent(j)];
    through[j] = h[j] + engine::length(rs.rest_offset(j));
  }
  const auto ee_of = [&](Role r) {
    for (const auto& c : s.chains)
      if (c.role == r) return c.joints.back();
    return 0;
  };
  for (Role r : roles) {
    s.end_effectors.push_back(ee_of(r));
    s.chain_lengths.push_back(h[ee_of(r)]);
  }
  for (Role r : foot_roles) s.feet.push_back(ee_of(r));
  double h_foot = 0;
  for (int f : s.feet) h_foot = std::max(h_foot, h[f]);
  const bool has_head = std::find(roles.begin(), roles.end(), Role::kHead) != roles.end();
  s.height = h_foot + (has_head ? h[ee_of(Role::kHead)] : h_foot);
  s.leg_length = 0.5 * (h[ee_of(Role::kHindLeft)] + h[ee_of(Role::kHindRight)]);
  return s;
}

std::string describe(const Skeleton& original, const SidePairing& s) {
  std::ostringstream o;
  const auto& rs = s.reduced.skeleton;
  o << s.source << ": root " << rs.name(0) << ", " << rs.joint_count() << " of " << original.joint_count()
    << " joints kept, H = " << s.height << "\n";
  for (const auto& c : s.chains) {
    o << "  " << role_name(c.role) << ": ";
    for (size_t i = 0; i < c.joints.size(); ++i) o << (i ? " > " : "") << rs.name(c.joints[i]);
    o << "\n";
  }
  if (!s.dropped.empty()) {
    o << "  dropped " << s.dropped.size() << ":";
    for (const auto& d : s.dropped) o << " " << d;
    o << "\n";
  }
  return o.str();
}

std::vector<Role> present_roles(const SideRaw& raw) {
  std::vector<Role> out;
  for (Role r : kAllRoles)
    if (r != Role::kSpine && raw.limbs.count(r)) out.push_back(r);
  return out;
}

// "hind-left LeftUpLeg..LeftFoot_End, ...; unassigned: a, b" for failure messages.
std::string role_summary(const Skeleton& sk, const SideRaw& raw) {
  std::string s;
  std::vector<bool> used(sk.joint_count(), false);
  for (int j : raw.spine) used[j] = true;
  for (const auto& [role, chain] : raw.limbs) {
    s += std::string(s.empty() ? "" : ", ") + role_name(role) + " " + sk.name(chain.front()) + ".." +
         sk.name(chain.back());
    for (int j : chain) used[j] = true;
  }
  std::string rest;
  for (int c : sk.children(raw.root))
    if (!used[c]) rest += (rest.empty() ? "" : ", ") + sk.name(c);
  if (!rest.empty()) s += "; unassigned chains: " + rest;
  return s;
}

}  // namespace

const char* role_name(Role role) {
  switch (role) {
    case Role::kSpine: return "spine";
    case Role::kHead: return "head";
    case Role::kFrontLeft: return "front-left";
    case Role::kFrontRight: return "front-right";
    case Role::kHindLeft: return "hind-left";
    case Role::kHindRight: return "hind-right";
    case Role::kTail: return "tail";
  }
  return "?";
}

bool role_from_name(const std::string& name, Role* out) {
  for (Role r : kAllRoles)
    if (name == role_name(r)) {
      *out = r;
      return true;
    }
  return false;
}

std::vector<int> ReducedSkeleton::topology_parents() const {
  std::vector<int> p = skeleton.parents();
  p.push_back(0);
  return p;
}

Result<Pairing> pair_skeletons(const Skeleton& source, const engine::Motion& source_reference, const Skeleton& target,
                               const engine::Motion& target_reference, const PairingOptions& options,
                               const std::string& source_name, const std::string& target_name) {
  auto src = detail::analyse_side(source, source_reference, options.source, source_name);
  if (!src) return src.status();
  auto dst = detail::analyse_side(target, target_reference, options.target, target_name);
  if (!dst) {
    const auto roles = present_roles(*src);
    std::string have;
    for (Role r : roles) have += std::string(have.empty() ? "" : ", ") + role_name(r);
    return Status::error(dst.message() + " (" + source_name + " has " + have + ")");
  }
  Pairing p;
  std::vector<Role> common;
  std::string unmatched;
  bool essential_missing = false;  // only a tail may be missing on one side
  for (Role r : present_roles(*src)) {
    if (dst->limbs.count(r)) {
      common.push_back(r);
    } else {
      unmatched += std::string(" ") + role_name(r) + " (only in " + source_name + ")";
      essential_missing |= r != Role::kTail;
    }
  }
  for (Role r : present_roles(*dst)) {
    if (src->limbs.count(r)) continue;
    unmatched += std::string(" ") + role_name(r) + " (only in " + target_name + ")";
    essential_missing |= r != Role::kTail;
  }
  if (essential_missing) {
    return Status::error(format_error(target_name, 0, "no pairing: the chains differ:" + unmatched,
                                      source_name + ": " + role_summary(source, *src),
                                      target_name + ": " + role_summary(target, *dst)));
  }
  p.foot_roles = {Role::kHindLeft, Role::kHindRight};
  if (src->front_on_ground && dst->front_on_ground) {
    p.foot_roles.push_back(Role::kFrontLeft);
    p.foot_roles.push_back(Role::kFrontRight);
  }
  p.ee_roles = p.foot_roles;
  for (Role r : common)
    if (std::find(p.ee_roles.begin(), p.ee_roles.end(), r) == p.ee_roles.end()) p.ee_roles.push_back(r);
  p.source = build_side(source, *src, p.ee_roles, p.foot_roles, source_name);
  p.target = build_side(target, *dst, p.ee_roles, p.foot_roles, target_name);

  TopologyOptions so, to;
  so.chain_continues = p.source.reduced.chain_continues;
  to.chain_continues = p.target.reduced.chain_continues;
  auto ps = plan_topology(p.source.reduced.topology_parents(), so);
  auto pt = plan_topology(p.target.reduced.topology_parents(), to);
  if (!ps || !pt) return ps ? pt.status() : ps.status();
  if (ps->final_slots != pt->final_slots) {
    return Status::error(format_error(target_name, 0, "no pairing: the chains differ",
                                      source_name + " pools to " + std::to_string(ps->final_slots) + " slots",
                                      std::to_string(pt->final_slots) + " slots\n" + describe(source, p.source) +
                                          describe(target, p.target)));
  }
  p.final_slots = ps->final_slots;
  std::ostringstream o;
  o << "pairing " << source_name << " -> " << target_name << ": " << p.ee_roles.size()
    << " end-effectors matched by role, " << p.final_slots << " pooled slots\n";
  if (!unmatched.empty()) o << "  no counterpart, dropped:" << unmatched << "\n";
  o << describe(source, p.source) << describe(target, p.target);
  p.description = o.str();
  return p;
}

engine::Motion reduce_motion(const ReducedSkeleton& red, const Skeleton& original, const engine::Motion& motion) {
  const int rn = red.skeleton.joint_count();
  engine::MotionDesc d;
  d.frame_time_s = motion.frame_time_s();
  d.frame_count = motion.frame_count();
  d.joint_count = rn;
  d.local_translations.resize(static_cast<size_t>(d.frame_count) * rn);
  d.local_rotations.resize(d.local_translations.size());
  const int root = red.original_of[0];
  for (int f = 0; f < motion.frame_count(); ++f) {
    engine::Vec3 root_pos = motion.translation(f, root);
    engine::Quat root_rot = motion.rotation(f, root);
    if (root != 0) {
      const auto w = engine::world_pose(original, motion, f);
      root_pos = w.positions[root];
      root_rot = w.rotations[root];
    }
    for (int r = 0; r < rn; ++r) {
      const size_t i = static_cast<size_t>(f) * rn + r;
      const int j = red.original_of[r];
      d.local_translations[i] = r == 0 ? root_pos : motion.translation(f, j);
      d.local_rotations[i] = r == 0 ? root_rot : motion.rotation(f, j);
    }
  }
  auto m = engine::Motion::build(std::move(d), red.skeleton, "reduce_motion");
  return m ? *m : engine::Motion::rest_pose(red.skeleton, motion.frame_time_s());
}

}  // namespace p2m::retarget
