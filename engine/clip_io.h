// Loading any supported file by extension (.bvh, .gltf, .glb) and saving clips (.bvh, .glb, .gltf).
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "engine/clip.h"
#include "engine/status.h"

namespace p2m::engine {

struct LoadOptions {
  double gltf_sample_fps = 30.0;     // glTF animations are resampled at this rate
  std::string gltf_animation;        // empty: the first animation (or the rest pose if none)
  std::atomic<float>* progress = nullptr;  // BVH: the fraction of frames read (a loading bar)
};

// One clip: a BVH file, or one glTF animation (the rest pose when the file has none).
Result<Clip> load_clip(const std::string& path, const LoadOptions& options = {});
// Every pose a file offers as unordered poses: all BVH frames, or every glTF animation plus
// the rest pose, each as a separate clip on the same skeleton.
Result<std::vector<Clip>> load_pose_sources(const std::string& path, const LoadOptions& options = {});
// The index of the clip named `animation` (empty: the first) in what load_pose_sources returned.
Result<size_t> find_clip(const std::vector<Clip>& clips, const std::string& path, const std::string& animation);
enum class RootMotion { Keep, InPlace };
// RootMotion from "keep" / "in-place"; false for anything else.
bool root_motion_from_name(const std::string& name, RootMotion* out);

struct SaveOptions {
  // glTF output: the glTF/GLB the clip's skeleton came from, written back with the clip added as an
  // animation; empty: a generated character (joints and a proxy mesh). Ignored for BVH.
  std::string target_asset;
  bool replace_animations = false;     // glTF on an asset: drop the asset's own animations
  std::string animation_name;          // glTF: empty means the clip's name
  RootMotion root_motion = RootMotion::Keep;  // InPlace: the root keeps frame 0's ground position
};

// Writes a clip by the output's extension (.bvh, .glb, .gltf) through a temporary file renamed
// into place (engine/bvh_writer.h, engine/gltf_writer.h).
Status save_clip(const std::string& path, const Clip& clip, const SaveOptions& options = {});
// The clip with its root's travel on the ground plane removed (the up axis as analysis finds it).
Clip without_root_travel(const Clip& clip);

}  // namespace p2m::engine
