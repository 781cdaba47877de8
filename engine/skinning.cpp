// CPU linear blend skinning: blend the four joint transforms, then apply the blend once.
#include "engine/skinning.h"
#include "engine/check.h"


namespace p2m::engine {

Status check_mesh_binding(const SkinnedMesh& mesh, const Skeleton& skeleton, const std::string& what) {
  const int n = static_cast<int>(mesh.joint_names.size());
  if (skeleton.joint_count() != n)
    return Status::error(format_error(what, 0, "skeleton does not match the mesh of " + mesh.source,
                                      std::to_string(n) + " joints (the mesh's skin)", std::to_string(skeleton.joint_count())));
  for (int j = 0; j < n; ++j)
    if (skeleton.name(j) != mesh.joint_names[static_cast<size_t>(j)])
      return Status::error(format_error(what, 0, "skeleton does not match the mesh of " + mesh.source,
                                        "joint " + std::to_string(j) + " '" + mesh.joint_names[static_cast<size_t>(j)] + "'",
                                        "'" + skeleton.name(j) + "'"));
  return Status::ok();
}

std::vector<AffineMap> skin_transforms(const SkinnedMesh& mesh, const WorldPose& pose) {
  P2M_CHECK(pose.positions.size() == mesh.bind.size(), "pose and mesh differ: check_mesh_binding first");
  std::vector<AffineMap> out(mesh.bind.size());
  for (size_t j = 0; j < out.size(); ++j) out[j] = AffineMap{to_matrix(pose.rotations[j]), pose.positions[j]} * mesh.bind[j];
  return out;
}

void skin_primitive(const MeshPrimitive& p, std::span<const AffineMap> skin, std::span<Vec3> positions, std::span<Vec3> normals) {
  const int n = p.vertex_count();
  P2M_CHECK(positions.size() == static_cast<size_t>(n) && (normals.empty() || normals.size() == positions.size()),
            "one position (and normal, if any) per bind vertex");
  for (int v = 0; v < n; ++v) {
    AffineMap blend;
    blend.linear = Mat3{{{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}}};
    for (int i = 0; i < kMaxInfluences; ++i) {
      const size_t k = static_cast<size_t>(v) * kMaxInfluences + static_cast<size_t>(i);
      const double w = p.weights[k];
      if (w == 0) continue;
      const AffineMap& m = skin[p.joints[k]];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) blend.linear[r][c] += w * m.linear[r][c];
      blend.translation += m.translation * w;
    }
    const size_t b = static_cast<size_t>(v) * 3;
    positions[static_cast<size_t>(v)] = blend.apply({p.positions[b], p.positions[b + 1], p.positions[b + 2]});
    if (!normals.empty()) normals[static_cast<size_t>(v)] = normalize(blend.linear * Vec3{p.normals[b], p.normals[b + 1], p.normals[b + 2]});
  }
}

std::vector<Vec3> skinned_positions(const SkinnedMesh& mesh, const Skeleton& skeleton, const Motion& motion, int frame) {
  const std::vector<AffineMap> skin = skin_transforms(mesh, world_pose(skeleton, motion, frame));
  std::vector<Vec3> out(static_cast<size_t>(mesh.vertex_count()));
  size_t at = 0;
  for (const MeshPrimitive& p : mesh.primitives) {
    const size_t n = static_cast<size_t>(p.vertex_count());
    skin_primitive(p, skin, std::span<Vec3>(out).subspan(at, n));
    at += n;
  }
  return out;
}

}  // namespace p2m::engine
