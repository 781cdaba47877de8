// Loading any supported file by extension (.bvh, .gltf, .glb) and saving clips (.bvh).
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
// Writes a clip as BVH through a temporary file renamed into place.
Status save_clip(const std::string& path, const Clip& clip);

}  // namespace p2m::engine
