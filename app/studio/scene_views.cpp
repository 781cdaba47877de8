// Scene building for the viewports: each side shows one track on a stage fitted to its whole
// clip, so the ground does not jump while playing.
#include "app/studio/scene_views.h"

#include "engine/render/gl_loader.h"
#include "engine/render/scene_builder.h"

namespace p2m::studio {

Result<SceneViews> SceneViews::create() {
  // 4x MSAA keeps thin bones smooth on a GPU; on llvmpipe (Xvfb, OSMesa) it costs ~10 ms of
  // CPU per frame, which the training worker needs more, so software GL draws without it.
  const bool software = render::gl_description().find("llvmpipe") != std::string::npos;
  auto r = render::Renderer::create({software ? 0 : 4});
  if (!r) return r.status();
  return SceneViews(std::move(*r));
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
      const render::ClipTrack& track = v->track;
      if (laid_out_[side] != &track) {
        laid_out_[side] = &track;
        layout_[side] = render::layout_side_by_side({{&track, 0, std::max(0, track.frame_count - 1)}}, options);
        studio.frame_camera[side] = true;
      }
      options.stage = layout_[side].stage;
      const int frame = side == 0 ? studio.playback.frame() : frame_of(*v, studio.playback.time_s());
      scene = render::build_scene({{&track, frame, layout_[side].offsets[0], render::track_colour(side)}}, options);
      // The camera frames this pose with room around it (a clip that travels far would
      // otherwise shrink to a speck) and, when following, keeps the skeleton in the middle.
      render::Bounds pose;
      for (int j = 0; j < track.joint_count; ++j) pose.add(track.position(frame, j) + layout_[side].offsets[0]);
      const glm::vec3 centre = pose.centre();
      if (studio.frame_camera[side]) {
        render::Bounds box;
        box.add(pose);
        box.add(glm::vec3(centre.x, 0, centre.z), track.height * 0.9f);
        studio.camera[side].frame(box, static_cast<float>(req.width) / static_cast<float>(req.height));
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
