// Pairing a source with a target creature: matching roles, reduced skeletons and motions.
// The analysis of each side (roles, feet, axes, height) is engine::analyze_side.
#include "retarget/pairing.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "engine/kinematics.h"
#include "retarget/topology.h"

namespace p2m::retarget {

using engine::SideAnalysis;
using engine::Skeleton;
using engine::Vec3;

namespace {

SidePairing build_side(const Skeleton& sk, const SideAnalysis& raw, const std::vector<Role>& roles,
                       const std::vector<Role>& foot_roles, const std::string& name) {
  const int n = sk.joint_count();
  SidePairing s;
  s.source = name;
  s.up = raw.up;
  // Role priority of every kept joint; a joint's subtree priority orders the children.
  std::vector<int> prio(n, 1000);
  std::vector<bool> keep(n, false);
  keep[raw.body_root] = true;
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
    if (keep[j] && j != raw.body_root) sub[sk.parent(j)] = std::min(sub[sk.parent(j)], sub[j]);
  std::vector<std::vector<int>> kids(n);
  for (int j = 0; j < n; ++j)
    if (keep[j] && j != raw.body_root) kids[sk.parent(j)].push_back(j);
  for (auto& k : kids)
    std::sort(k.begin(), k.end(), [&](int a, int b) { return sub[a] < sub[b] || (sub[a] == sub[b] && a < b); });

  ReducedSkeleton& red = s.reduced;
  red.file_up = raw.up;
  red.reduced_of.assign(n, -1);
  std::vector<int> stack{raw.body_root};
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
    const engine::Quat c = red.to_canonical();
    d.rest_offsets.push_back(r == 0 ? engine::rotate(c, rest.positions[j]) : sk.rest_offset(j));
    d.rest_rotations.push_back(r == 0 ? engine::normalize(c * rest.rotations[j]) : sk.rest_rotation(j));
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
  s.height = raw.height;  // the side's own H (engine::analyze_side), whatever the other side is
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

std::vector<Role> present_roles(const SideAnalysis& raw) {
  std::vector<Role> out;
  for (Role r : kAllRoles)
    if (r != Role::kSpine && raw.limbs.count(r)) out.push_back(r);
  return out;
}

// "hind-left LeftUpLeg..LeftFoot_End, ...; unassigned: a, b" for failure messages.
std::string role_summary(const Skeleton& sk, const SideAnalysis& raw) {
  std::string s;
  std::vector<bool> used(sk.joint_count(), false);
  for (int j : raw.spine) used[j] = true;
  for (const auto& [role, chain] : raw.limbs) {
    s += std::string(s.empty() ? "" : ", ") + role_name(role) + " " + sk.name(chain.front()) + ".." +
         sk.name(chain.back());
    for (int j : chain) used[j] = true;
  }
  std::string rest;
  for (int c : sk.children(raw.body_root))
    if (!used[c]) rest += (rest.empty() ? "" : ", ") + sk.name(c);
  if (!rest.empty()) s += "; unassigned chains: " + rest;
  return s;
}

}  // namespace

namespace {

engine::Quat canonical_turn(engine::UpAxis up) {
  // Z-up -> Y-up: -90 degrees about X, (x, y, z) -> (x, z, -y).
  return up == engine::UpAxis::Y ? engine::Quat{} : engine::axis_angle({1, 0, 0}, -engine::kPi / 2);
}

}  // namespace

engine::Quat ReducedSkeleton::to_canonical() const { return canonical_turn(file_up); }

engine::Motion to_side_frame(const SidePairing& side, const Skeleton& sk, const engine::Motion& motion,
                             std::optional<engine::UpAxis> known_up) {
  const ReducedSkeleton& red = side.reduced;
  double paired = 0, here = 0;  // bone lengths of the kept joints, in the paired and in this clip's units
  for (int r = 1; r < red.skeleton.joint_count() && r < static_cast<int>(red.original_of.size()); ++r) {
    if (red.original_of[r] >= sk.joint_count()) continue;
    paired += engine::length(red.skeleton.rest_offset(r));
    here += engine::length(sk.rest_offset(red.original_of[r]));
  }
  const double scale = paired > 0 && here > 0 ? paired / here : 1.0;
  const engine::UpAxis up = known_up ? *known_up : engine::analyze_skeleton(sk, motion).up;
  if (up == side.up && std::fabs(scale - 1.0) < 1e-9) return motion;
  const engine::Quat turn = engine::normalize(engine::conjugate(canonical_turn(side.up)) * canonical_turn(up));
  engine::MotionDesc d = motion.desc();
  for (int f = 0; f < d.frame_count; ++f)
    for (int j = 0; j < d.joint_count; ++j) {
      const size_t i = static_cast<size_t>(f) * d.joint_count + j;
      d.local_translations[i] = d.local_translations[i] * scale;
      if (sk.parent(j) >= 0) continue;
      d.local_translations[i] = engine::rotate(turn, d.local_translations[i]);
      d.local_rotations[i] = engine::normalize(turn * d.local_rotations[i]);
    }
  auto m = engine::Motion::build(std::move(d), sk, "to_side_frame");
  // A rigid turn and a scale of a valid motion stay valid.
  return m ? *m : motion;
}

std::vector<int> ReducedSkeleton::topology_parents() const {
  std::vector<int> p = skeleton.parents();
  p.push_back(0);
  return p;
}

namespace {

// One side's analysis over all its files (those of another skeleton are refused, naming the file).
Result<SideAnalysis> analyze(const std::vector<engine::Clip>& clips, const SideOptions& options, const char* side) {
  if (clips.empty()) return Status::error(format_error(side, 0, "no files", "at least one clip or pose file", "none"));
  std::vector<engine::SideFile> files;
  for (const engine::Clip& c : clips) files.push_back({&c.skeleton, &c.motion, c.source.empty() ? c.name : c.source, c.up});
  return engine::analyze_side(files, options);
}

std::string role_list(const SideAnalysis& a) {
  std::string s;
  for (Role r : present_roles(a)) s += std::string(s.empty() ? "" : ", ") + role_name(r);
  return s;
}

std::vector<int> level_slots(const TopologyPlan& plan) {
  std::vector<int> out;
  for (const LayerPlan& l : plan.layers) out.push_back(l.in_slots);
  out.push_back(plan.final_slots);
  return out;
}

}  // namespace

Result<Pairing> pair_skeletons(const std::vector<engine::Clip>& source, const std::vector<engine::Clip>& target,
                               const PairingOptions& options) {
  auto src = analyze(source, options.source, "source");
  if (!src) return src.status();
  auto dst = analyze(target, options.target, "target");
  if (!dst) return dst.status();
  // A side without roles is the file at fault; its message lists its chains.
  if (!src->has_roles()) return src->roles;
  if (!dst->has_roles()) return Status::error(dst->roles.message() + " (" + src->file + " has " + role_list(*src) + ")");
  const Skeleton& source_sk = source.front().skeleton;
  const Skeleton& target_sk = target.front().skeleton;
  const std::string& source_name = src->file;
  const std::string& target_name = dst->file;
  Pairing p;
  std::vector<Role> common;
  std::string unmatched;
  // Only a tail may be missing on one side; the side missing an essential role is at fault.
  std::string missing_in_source, missing_in_target;
  for (Role r : present_roles(*src)) {
    if (dst->limbs.count(r)) {
      common.push_back(r);
    } else {
      unmatched += std::string(" ") + role_name(r) + " (only in " + source_name + ")";
      if (r != Role::kTail) missing_in_target += std::string(missing_in_target.empty() ? "" : ", ") + role_name(r);
    }
  }
  for (Role r : present_roles(*dst)) {
    if (src->limbs.count(r)) continue;
    unmatched += std::string(" ") + role_name(r) + " (only in " + target_name + ")";
    if (r != Role::kTail) missing_in_source += std::string(missing_in_source.empty() ? "" : ", ") + role_name(r);
  }
  if (!missing_in_source.empty() || !missing_in_target.empty()) {
    const bool target_at_fault = !missing_in_target.empty();
    const std::string& at_fault = target_at_fault ? target_name : source_name;
    const std::string& missing = target_at_fault ? missing_in_target : missing_in_source;
    return Status::error(format_error(at_fault, 0, "no pairing: the chains differ: no " + missing + " chain here",
                                      (target_at_fault ? source_name : target_name) + "'s roles: " +
                                          role_summary(target_at_fault ? source_sk : target_sk,
                                                       target_at_fault ? *src : *dst),
                                      role_summary(target_at_fault ? target_sk : source_sk,
                                                   target_at_fault ? *dst : *src)));
  }
  p.foot_roles = {Role::kHindLeft, Role::kHindRight};
  if (src->front_on_ground && dst->front_on_ground) {
    p.foot_roles.push_back(Role::kFrontLeft);
    p.foot_roles.push_back(Role::kFrontRight);
  }
  p.ee_roles = p.foot_roles;
  for (Role r : common)
    if (std::find(p.ee_roles.begin(), p.ee_roles.end(), r) == p.ee_roles.end()) p.ee_roles.push_back(r);
  p.source = build_side(source_sk, *src, p.ee_roles, p.foot_roles, source_name);
  p.target = build_side(target_sk, *dst, p.ee_roles, p.foot_roles, target_name);

  TopologyOptions so, to;
  so.chain_continues = p.source.reduced.chain_continues;
  to.chain_continues = p.target.reduced.chain_continues;
  auto ps = plan_topology(p.source.reduced.topology_parents(), so);
  auto pt = plan_topology(p.target.reduced.topology_parents(), to);
  if (!ps || !pt) return ps ? pt.status() : ps.status();
  if (ps->final_slots != pt->final_slots) {
    return Status::error(format_error(target_name, 0, "no pairing: the chains differ",
                                      source_name + " pools to " + std::to_string(ps->final_slots) + " slots",
                                      std::to_string(pt->final_slots) + " slots\n" + describe(source_sk, p.source) +
                                          describe(target_sk, p.target)));
  }
  p.source_level_slots = level_slots(*ps);
  p.target_level_slots = level_slots(*pt);
  p.final_slots = ps->final_slots;
  std::ostringstream o;
  o << "pairing " << source_name << " -> " << target_name << ": " << p.ee_roles.size()
    << " end-effectors matched by role, " << p.final_slots << " pooled slots\n";
  if (!unmatched.empty()) o << "  no counterpart, dropped:" << unmatched << "\n";
  o << describe(source_sk, p.source) << describe(target_sk, p.target);
  p.description = o.str();
  return p;
}

Result<Pairing> pair_skeletons(const Skeleton& source, const engine::Motion& source_reference, const Skeleton& target,
                               const engine::Motion& target_reference, const PairingOptions& options,
                               const std::string& source_name, const std::string& target_name) {
  const std::vector<engine::Clip> s{{source_name, "", source, source_reference}};
  const std::vector<engine::Clip> t{{target_name, "", target, target_reference}};
  return pair_skeletons(s, t, options);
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
    root_pos = engine::rotate(red.to_canonical(), root_pos);
    root_rot = engine::normalize(red.to_canonical() * root_rot);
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
