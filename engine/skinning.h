// Linear blend skinning on the CPU, in double precision: the reference the GPU path, the mesh
// bounds of the camera framing and the tests use. A vertex at a pose is
// sum_i w_i * world(j_i) * bind[j_i] * x, world() from our forward kinematics.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/gltf_mesh.h"
#include "engine/kinematics.h"
#include "engine/motion.h"
#include "engine/skeleton.h"

namespace p2m::engine {

// The skeleton a mesh is bound to must be the one it was read with: same joint count, same
// names in the same order (a BVH written on the Fox's skeleton qualifies). `what` names the
// clip in the message.
Status check_mesh_binding(const SkinnedMesh& mesh, const Skeleton& skeleton, const std::string& what);

// Per joint: world(j) * bind[j], the transform from bind space to the posed world.
std::vector<AffineMap> skin_transforms(const SkinnedMesh& mesh, const WorldPose& pose);

// Skinned positions (and unit normals, when `normals` is not empty) of one primitive.
void skin_primitive(const MeshPrimitive& primitive, std::span<const AffineMap> skin, std::span<Vec3> positions,
                    std::span<Vec3> normals = {});

// Every primitive's skinned positions at frame `frame` of `motion`, primitives in order.
std::vector<Vec3> skinned_positions(const SkinnedMesh& mesh, const Skeleton& skeleton, const Motion& motion, int frame);

}  // namespace p2m::engine
