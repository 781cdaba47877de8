// File-format dispatch: the one place that maps an extension to a reader or writer.
#include "engine/clip_io.h"

#include <algorithm>

#include "engine/bvh_reader.h"
#include "engine/bvh_writer.h"
#include "engine/gltf_reader.h"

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
  return Clip{path, "rest pose", asset.skeleton, asset.rest_pose};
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

Status save_clip(const std::string& path, const Clip& clip) {
  if (format_of(path) != Format::Bvh)
    return Status::error(format_error(path, 0, "unsupported output type", "a .bvh file"));
  return write_bvh_file(path, clip.skeleton, clip.motion);
}

}  // namespace p2m::engine
