// File-format dispatch: the one place that maps an extension to a reader or writer.
#include "engine/clip_io.h"

#include <algorithm>

#include "engine/analysis.h"
#include "engine/bvh_reader.h"
#include "engine/bvh_writer.h"
#include "engine/gltf_reader.h"
#include "engine/gltf_writer.h"

namespace p2m::engine {

namespace {

enum class Format { Bvh, Gltf, Unknown };

Format format_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return Format::Unknown;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "bvh") return Format::Bvh;
  if (ext == "gltf" || ext == "glb") return Format::Gltf;
  return Format::Unknown;
}

Status unknown_format(const std::string& path) {
  return Status::error(format_error(path, 0, "unsupported file type", "a .bvh, .gltf or .glb file"));
}

Clip rest_clip(const GltfAsset& asset, const std::string& path) {
  return Clip{path, "rest pose", asset.skeleton, asset.rest_pose, UpAxis::Y};
}

}  // namespace

Result<size_t> find_clip(const std::vector<Clip>& clips, const std::string& path, const std::string& animation) {
  if (clips.empty()) return Status::error(format_error(path, 0, "file holds no clip", "a skeleton with poses"));
  if (animation.empty()) return size_t{0};
  for (size_t i = 0; i < clips.size(); ++i)
    if (clips[i].name == animation) return i;
  std::string names;
  for (const Clip& c : clips) names += (names.empty() ? "'" : ", '") + c.name + "'";
  return Status::error(format_error(path, 0, "no animation named '" + animation + "'", "one of " + names));
}

Result<Clip> load_clip(const std::string& path, const LoadOptions& options) {
  auto clips = load_pose_sources(path, options);
  if (!clips) return clips.status();
  auto index = find_clip(*clips, path, options.gltf_animation);
  if (!index) return index.status();
  return std::move((*clips)[*index]);
}

Result<std::vector<Clip>> load_pose_sources(const std::string& path, const LoadOptions& options) {
  switch (format_of(path)) {
    case Format::Bvh: {
      BvhReadOptions bo;
      bo.progress = options.progress;
      auto r = read_bvh_file(path, bo);
      if (!r) return r.status();
      std::vector<Clip> one;  // not an initializer list: that would copy the whole motion
      one.push_back(std::move(*r));
      return one;
    }
    case Format::Gltf: {
      GltfReadOptions go;
      go.sample_fps = options.gltf_sample_fps;
      auto asset = read_gltf_file(path, go);
      if (!asset) return asset.status();
      std::vector<Clip> out = asset->animations;
      out.push_back(rest_clip(*asset, path));
      return out;
    }
    case Format::Unknown: break;
  }
  return unknown_format(path);
}

bool root_motion_from_name(const std::string& name, RootMotion* out) {
  if (name == "keep") *out = RootMotion::Keep;
  else if (name == "in-place") *out = RootMotion::InPlace;
  else return false;
  return true;
}

Clip without_root_travel(const Clip& clip) {
  const int up = up_index(analyze_clip(clip).up);
  MotionDesc d = clip.motion.desc();
  const Vec3 start = clip.motion.root_translation(0);
  for (int f = 0; f < d.frame_count; ++f) {
    Vec3& t = d.local_translations[static_cast<size_t>(f) * static_cast<size_t>(d.joint_count)];
    for (int a = 0; a < 3; ++a)
      if (a != up) t[a] = start[a];
  }
  auto motion = Motion::build(std::move(d), clip.skeleton, clip.source);
  // Frame 0's values are finite, so the result is valid whenever the clip was.
  return motion ? Clip{clip.source, clip.name, clip.skeleton, std::move(*motion), clip.up} : clip;
}

Status save_clip(const std::string& path, const Clip& clip, const SaveOptions& options) {
  if (options.root_motion == RootMotion::InPlace) {
    SaveOptions keep = options;
    keep.root_motion = RootMotion::Keep;
    return save_clip(path, without_root_travel(clip), keep);
  }
  GltfWriteOptions go;
  go.animation_name = options.animation_name;
  go.replace_animations = options.replace_animations;
  switch (format_of(path)) {
    case Format::Bvh: return write_bvh_file(path, clip.skeleton, clip.motion);
    case Format::Gltf:
      return options.target_asset.empty() ? write_gltf_proxy(path, clip, go)
                                          : write_gltf_on_asset(path, options.target_asset, clip, go);
    case Format::Unknown: break;
  }
  return Status::error(format_error(path, 0, "unsupported output type", "a .bvh, .glb or .gltf file"));
}

}  // namespace p2m::engine
