// Scene building for the viewports: each side shows one track (with its glTF's skinned mesh
// when there is one) on a stage fitted to its whole clip, so the ground does not jump while
// playing; the camera frames the whole clip, or, when following, the largest pose it takes.
#include "app/studio/scene_views.h"

#include <algorithm>
#include <filesystem>

#include "engine/gltf_mesh.h"
#include "engine/render/gl_loader.h"
#include "engine/skinning.h"
#include "engine/render/scene_builder.h"

namespace p2m::studio {

Result<SceneViews> SceneViews::create(bool top_down, bool bgra) {
  // 4x MSAA keeps thin bones smooth on a GPU; on llvmpipe (Xvfb, OSMesa) it costs ~10 ms of
  // CPU per frame, which the training worker needs more, so software GL draws without it.
  const bool software = render::gl_description().find("llvmpipe") != std::string::npos;
  render::RendererOptions options;
  options.msaa_samples = software ? 0 : 4;
  options.mesh_lod_async = true;  // a dense mesh appears at once, whole, and coarser when its levels are built
  auto r = render::Renderer::create(options);
  if (!r) return r.status();
  return SceneViews(std::move(*r), top_down, bgra);
}

namespace {

bool is_gltf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".gltf" || ext == ".glb";
}

// What one frame shows: the joints, and the skinned mesh when drawn.
render::Bounds pose_bounds(const render::ClipTrack& t, int frame, bool mesh) {
  render::Bounds b;
  for (int j = 0; j < t.joint_count; ++j) b.add(t.position(frame, j));
  if (mesh) b.add(render::mesh_bounds(t, frame));
  return b;
}

// The largest pose of the clip around its own centre on the ground: framed once, it keeps every
// frame in view while the camera follows the character.
render::Bounds pose_envelope(const render::ClipTrack& t, bool mesh) {
  render::Bounds env;
  const int step = std::max(1, t.frame_count / 120);
  for (int f = 0; f < t.frame_count; f += step) {
    const render::Bounds b = pose_bounds(t, f, mesh);
    const glm::vec3 c(b.centre().x, 0, b.centre().z);
    env.add(b.lo - c);
    env.add(b.hi - c);
  }
  return env;
}

}  // namespace

const render::ClipTrack& SceneViews::track_for(Studio& studio, int side, const ClipView& v) {
  const std::string path = side == 0 ? (studio.source ? studio.source->path : "") : (studio.target ? studio.target->path : "");
  Meshed& m = meshed_[side];
  if (m.key != &v.track || m.mesh_path != path) {
    m = Meshed{};
    m.key = &v.track;
    m.mesh_path = path;
    if (is_gltf(path)) {
      auto it = meshes_.find(path);
      if (it == meshes_.end()) {
        auto read = engine::read_gltf_mesh(path);
        if (!read && read.message().find("no skinned mesh") == std::string::npos) studio.log.warning("mesh not drawn: " + read.message());
        for (const std::string& w : read.warnings) studio.log.warning(w);
        it = meshes_.emplace(path, read ? std::make_shared<const engine::SkinnedMesh>(std::move(*read)) : nullptr).first;
      }
      // The preview is on the target's skeleton; anything else (a pose set of another file) is not.
      if (it->second && v.clip && engine::check_mesh_binding(*it->second, v.clip->skeleton, path)) {
        m.track = v.track;
        m.has_mesh = static_cast<bool>(render::attach_mesh(m.track, *v.clip, it->second));
      }
    }
  }
  return m.has_mesh ? m.track : v.track;
}

Status SceneViews::render(Studio& studio, const ViewportRequest requests[2]) {
  for (int side = 0; side < 2; ++side) {
    const ViewportRequest& req = requests[side];
    if (req.width < 1 || req.height < 1) continue;
    const ClipView* v = studio.view(side == 0 ? Side::kSource : Side::kTarget);
    render::SceneOptions options;
    options.background = {0.105f, 0.11f, 0.125f, 1};
    render::Scene scene;
    scene.background = options.background;
    if (v) {
      const render::ClipTrack& track = track_for(studio, side, *v);
      options.mesh = studio.show_mesh;
      options.bones = studio.show_bones;
      const bool mesh = track.mesh && options.mesh;
      if (laid_out_[side] != &v->track) {
        laid_out_[side] = &v->track;
        layout_[side] = render::layout_side_by_side({{&track, 0, std::max(0, track.frame_count - 1)}}, options);
        studio.frame_camera[side] = true;
      }
      options.stage = layout_[side].stage;
      const int frame = side == 0 ? studio.playback.frame() : frame_of(*v, studio.playback.time_s());
      scene = render::build_scene({{&track, frame, layout_[side].offsets[0], render::track_colour(side)}}, options);
      render::Bounds pose = pose_bounds(track, frame, mesh);
      pose = {pose.lo + layout_[side].offsets[0], pose.hi + layout_[side].offsets[0]};
      const glm::vec3 centre = pose.centre();
      if (studio.frame_camera[side]) {
        const float aspect = static_cast<float>(req.width) / static_cast<float>(req.height);
        if (studio.follow_camera) {
          // Every pose of the clip fits while the camera keeps the character centred.
          const render::Bounds env = pose_envelope(track, mesh);
          const glm::vec3 c(centre.x, 0, centre.z);
          render::Bounds box;
          box.add(env.lo + c);
          box.add(env.hi + c);
          box.add(c, track.height * 0.6f);
          box.lo.y = 0;
          studio.camera[side].frame(box, aspect);
        } else {
          studio.camera[side].frame(layout_[side].view, aspect);  // the whole clip, travel included
        }
        studio.frame_camera[side] = false;
      }
      if (studio.follow_camera) {
        studio.camera[side].target.x = centre.x;
        studio.camera[side].target.z = centre.z;
      }
    } else {
      laid_out_[side] = nullptr;
    }
    if (Status s = targets_[side].render(renderer_, scene, studio.camera[side], req.width, req.height); !s) return s;
  }
  return Status::ok();
}

}  // namespace p2m::studio
