// retarget::pair_skeletons turned into names for the pairing panel and the contact strips.
#include "app/studio/pairing_info.h"

#include "retarget/pairing.h"

namespace p2m::studio {

namespace {

PairingSide side_of(const retarget::SidePairing& s) {
  PairingSide out;
  const engine::Skeleton& k = s.reduced.skeleton;
  for (const retarget::RoleChain& c : s.chains) {
    PairedChain pc;
    pc.role = retarget::role_name(c.role);
    for (int j : c.joints) pc.joints.push_back(k.name(j));
    out.chains.push_back(std::move(pc));
  }
  out.dropped = s.dropped;
  out.height = s.height;
  out.leg_length = s.leg_length;
  return out;
}

}  // namespace

retarget::PairingOptions pairing_options(const PairingEdits& edits) {
  retarget::PairingOptions o;
  o.source.drop_joints = edits.source_drop;
  o.target.drop_joints = edits.target_drop;
  // Unknown role names cannot come from the panel; a hand-edited settings file's are skipped.
  retarget::Role role{};
  for (const auto& [name, joint] : edits.source_ee)
    if (retarget::role_from_name(name, &role)) o.source.ee_map.emplace_back(role, joint);
  for (const auto& [name, joint] : edits.target_ee)
    if (retarget::role_from_name(name, &role)) o.target.ee_map.emplace_back(role, joint);
  return o;
}

Result<PairingInfo> compute_pairing(const engine::Clip& source, const std::vector<engine::Clip>& target_poses,
                                    const PairingEdits& edits) {
  const retarget::PairingOptions options = pairing_options(edits);
  auto p = retarget::pair_skeletons(std::vector<engine::Clip>{source}, target_poses, options);
  if (!p) return p.status();
  PairingInfo info;
  info.source = side_of(p->source);
  info.target = side_of(p->target);
  info.source.joints = source.skeleton.names();
  info.target.joints = target_poses.front().skeleton.names();
  const engine::Skeleton& sk = p->source.reduced.skeleton;
  const engine::Skeleton& tk = p->target.reduced.skeleton;
  for (size_t i = 0; i < p->ee_roles.size() && i < p->source.end_effectors.size() && i < p->target.end_effectors.size(); ++i)
    info.end_effectors.push_back({retarget::role_name(p->ee_roles[i]), sk.name(p->source.end_effectors[i]),
                                  tk.name(p->target.end_effectors[i])});
  for (size_t i = 0; i < p->foot_roles.size() && i < p->source.feet.size() && i < p->target.feet.size(); ++i)
    info.feet.push_back({retarget::role_name(p->foot_roles[i]), sk.name(p->source.feet[i]), tk.name(p->target.feet[i])});
  info.final_slots = p->final_slots;
  info.description = p->description;
  return info;
}


}  // namespace p2m::studio
