#include "retarget/mirror.h"

#include "engine/check.h"

namespace p2m::retarget {

namespace {

const RoleChain* chain_of(const SidePairing& side, Role role) {
  for (const RoleChain& c : side.chains)
    if (c.role == role && !c.joints.empty()) return &c;
  return nullptr;
}

// The reflection I - 2 a a^T about the plane normal to unit `a`.
engine::Mat3 reflection(engine::Vec3 a) {
  const double v[3] = {a.x, a.y, a.z};
  engine::Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = (r == c ? 1.0 : 0.0) - 2.0 * v[r] * v[c];
  return m;
}

}  // namespace

std::optional<MirrorMap> mirror_map(const SidePairing& side) {
  const engine::Skeleton& sk = side.reduced.skeleton;
  MirrorMap map;
  map.partner.resize(sk.joint_count());
  for (int j = 0; j < sk.joint_count(); ++j) map.partner[j] = j;
  engine::Vec3 across{};  // sum of left - right rest offsets: along the lateral axis when symmetric
  bool any_pair = false;
  for (auto [left_role, right_role] : {std::pair{Role::kFrontLeft, Role::kFrontRight}, std::pair{Role::kHindLeft, Role::kHindRight}}) {
    const RoleChain* left = chain_of(side, left_role);
    const RoleChain* right = chain_of(side, right_role);
    if (!left && !right) continue;
    if (!left || !right || left->joints.size() != right->joints.size()) return std::nullopt;
    for (size_t i = 0; i < left->joints.size(); ++i) {
      map.partner[left->joints[i]] = right->joints[i];
      map.partner[right->joints[i]] = left->joints[i];
      across += sk.rest_offset(left->joints[i]) - sk.rest_offset(right->joints[i]);
    }
    any_pair = true;
  }
  if (!any_pair || engine::length(across) < 1e-9) return std::nullopt;
  map.lateral = engine::normalize(across);
  for (int j = 1; j < sk.joint_count(); ++j)
    if (map.partner[sk.parent(j)] != sk.parent(map.partner[j])) return std::nullopt;
  const engine::Mat3 m = reflection(map.lateral);
  const double tolerance = kMirrorTolerance * side.height;
  for (int j = 1; j < sk.joint_count(); ++j)
    if (engine::length(m * sk.rest_offset(j) - sk.rest_offset(map.partner[j])) > tolerance) return std::nullopt;
  return map;
}

engine::Motion mirror_motion(const engine::Skeleton& reduced, const MirrorMap& map, const engine::Motion& motion) {
  P2M_CHECK(motion.joint_count() == reduced.joint_count() && map.partner.size() == static_cast<size_t>(reduced.joint_count()),
            "mirror a motion of the skeleton the map was made for");
  const engine::Mat3 world = reflection({1, 0, 0});
  const engine::Mat3 local = reflection(map.lateral);
  const int n = reduced.joint_count();
  engine::MotionDesc d = motion.desc();
  for (int f = 0; f < motion.frame_count(); ++f)
    for (int j = 0; j < n; ++j) {
      const size_t to = static_cast<size_t>(f) * n + map.partner[j];
      const engine::Mat3& outer = j == 0 ? world : local;
      d.local_rotations[to] = engine::from_matrix(outer * engine::to_matrix(motion.rotation(f, j)) * local);
      d.local_translations[to] = outer * motion.translation(f, j);
    }
  auto m = engine::Motion::build(std::move(d), reduced, "mirror_motion");
  P2M_CHECK(static_cast<bool>(m), "a mirrored motion has the original's shape");
  return *m;
}

}  // namespace p2m::retarget
