// The pure C++ description of one picture, built without GL (scene_builder.h) and drawn by
// Renderer. Display space: Y up, ground at y = 0, one unit = one display unit (see ClipTrack).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/gltf_mesh.h"
#include "engine/render/camera.h"

namespace p2m::render {

// A tapered bone between two joints; spheres cover its ends.
struct BoneInstance {
  glm::vec3 from{0};
  float radius_from = 0;
  glm::vec3 to{0};
  float radius_to = 0;
  glm::vec4 colour{1};
};

struct SphereInstance {  // lit joint spheres
  glm::vec3 centre{0};
  float radius = 0;
  glm::vec4 colour{1};
};

struct DiscInstance {  // unlit discs lying on the ground: footprints
  glm::vec3 centre{0};
  float radius = 0;
  glm::vec4 colour{1};
};

struct FlatVertex {  // unlit geometry: grid lines, trajectory ribbons, the stage
  glm::vec3 position{0};
  glm::vec4 colour{1};
};

// A skinned mesh at one pose: the renderer uploads the mesh once (keyed by the pointer, for as
// long as it lives) and blends `joints` per vertex on the GPU.
struct MeshInstance {
  std::shared_ptr<const engine::SkinnedMesh> mesh;
  std::vector<glm::mat4> joints;  // per skeleton joint: bind space -> display space
  glm::vec4 tint{1};              // multiplies the material's colour
  Bounds bounds;                  // holds every skinned vertex (mesh_bounds); empty: unknown
};

// What was drawn for one clip, kept for tests and the GUI (where joints and feet landed).
struct SceneSkeleton {
  std::string name;
  glm::vec4 colour{1};
  int frame = 0;
  std::vector<glm::vec3> joint_positions;  // display space, this frame
  std::vector<int> feet;                   // joint indices
  std::vector<bool> foot_in_contact;       // per foot, this frame
  std::vector<glm::vec3> footprints;       // per foot: the ground point under it
  float joint_radius = 0;                  // display units
  float footprint_radius = 0;
};

struct Scene {
  glm::vec4 background{0.15f, 0.16f, 0.18f, 1};
  // Drawn first, in this order, on the ground without writing depth.
  std::vector<FlatVertex> ground_triangles;  // the stage
  std::vector<FlatVertex> ground_lines;      // grid, GL_LINES pairs
  std::vector<FlatVertex> path_triangles;    // trajectory ribbons
  std::vector<DiscInstance> footprints;
  // Then the meshes and the skeletons (ghosts included), depth tested. Where a mesh hides a
  // bone, the bone still shows faintly through it.
  std::vector<MeshInstance> meshes;
  std::vector<BoneInstance> bones;
  std::vector<SphereInstance> joints;

  std::vector<SceneSkeleton> skeletons;
  Bounds bounds;  // everything the camera should see
};

}  // namespace p2m::render
