// The frame order matters: ImGui records the viewport textures by name while the panels are
// built, and their content is drawn after ImGui::Render and before the UI is rasterised.
#include "app/studio/frontend.h"

#include <glad/gl.h>
#include <imgui.h>

#include <cstring>
#include <string>

#include "engine/render/gl_loader.h"

namespace p2m::studio {

Result<Frontend> Frontend::create(bool framebuffer_bgra) {
  apply_theme();
  auto renderer = ImGuiRenderer::create();
  if (!renderer) return renderer.status();
  // Software GL keeps framebuffer 0's pixels across swaps (see ui_canvas.h): draw there directly.
  // Its rows are stored top-down, so the viewports store theirs so too and copy over unflipped.
  const std::string gl = render::gl_description();
  const bool direct = gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos;
  auto views = SceneViews::create(direct, framebuffer_bgra);
  if (!views) return views.status();
  Frontend f(std::move(*renderer), std::move(*views));
  f.canvas_ = UiCanvas(direct);
  return f;
}

Status Frontend::frame(Studio& studio, int fb_width, int fb_height) {
  studio.update(ImGui::GetIO().DeltaTime);
  return draw(studio, fb_width, fb_height);
}

Status Frontend::draw(Studio& studio, int fb_width, int fb_height) {
  const ImGuiIO& io = ImGui::GetIO();
  const double fps = io.DeltaTime > 0 ? 1.0 / io.DeltaTime : 0;
  fps_smoothed_ = fps_smoothed_ == 0 ? fps : fps_smoothed_ * 0.95 + fps * 0.05;
  ui_.quit = false;
  ui_.ui_fps = fps_smoothed_;
  ui_.viewport[0] = ui_.viewport[1] = {};
  for (int side = 0; side < 2; ++side) ui_.viewport_texture[side] = views_.texture(side);
  ui_.viewport_top_down = views_.top_down();
  ImGui::NewFrame();
  draw_ui(studio, ui_);
  ImGui::Render();
  // Viewports: only a side whose picture inputs changed is drawn again (a zero request skips it).
  ViewportRequest requests[2] = {ui_.viewport[0], ui_.viewport[1]};
  for (int side = 0; side < 2; ++side) {
    const ClipView* v = studio.view(side == 0 ? Side::kSource : Side::kTarget);
    ViewKey key;
    key.view = v;
    key.track = v ? &v->track : nullptr;
    key.frame = !v ? -1 : side == 0 ? studio.playback.frame() : frame_of(*v, studio.playback.time_s());
    key.width = requests[side].width;
    key.height = requests[side].height;
    key.camera = studio.camera[side];
    key.frame_camera = studio.frame_camera[side];
    key.follow = studio.follow_camera;
    if (key.same(view_key_[side])) {
      requests[side] = {};
    } else if (requests[side].width > 0 && requests[side].height > 0) {
      ++view_version_[side];
      view_key_[side] = key;
      // The render may move the camera (framing, following); the key keeps what produced it.
    }
  }
  if (Status s = views_.render(studio, requests); !s) return s;
  bool resized = false;
  if (Status s = canvas_.bind(fb_width, fb_height, &resized); !s) return s;
  if (resized) damage_.invalidate();
  const unsigned textures[2] = {views_.texture(0), views_.texture(1)};
  const std::vector<PixelRect> dirty =
      damage_.update(ImGui::GetDrawData(), fb_width, fb_height, [&](std::uintptr_t tex) -> std::uint64_t {
        for (int side = 0; side < 2; ++side)
          if (tex == textures[side]) return view_version_[side];
        return 0;
      });
  std::vector<BlitImage> blits;
  if (copy_viewports_)
    blits = find_blit_images(ImGui::GetDrawData(), fb_width, fb_height, [&](std::uintptr_t tex) -> BlitSource {
      for (int side = 0; side < 2; ++side)
        if (tex == textures[side]) return views_.blit_source(side);
      return {};
    });
  copied_viewports_ = static_cast<int>(blits.size());
  const std::vector<RedrawRegion> regions = redraw_regions(dirty, blits);
  redrawn_pixels_ = 0;
  if (!regions.empty()) {
    glClearColor(0.08f, 0.085f, 0.095f, 1);
    glEnable(GL_SCISSOR_TEST);
    for (const RedrawRegion& r : regions) {
      redrawn_pixels_ += r.rect.area();
      if (r.first_command > 0) continue;  // an opaque image is copied over all of it
      glScissor(r.rect.x0, fb_height - r.rect.y1, r.rect.x1 - r.rect.x0, r.rect.y1 - r.rect.y0);
      glClear(GL_COLOR_BUFFER_BIT);
    }
    glDisable(GL_SCISSOR_TEST);
    if (Status s = renderer_.render(ImGui::GetDrawData(), fb_width, fb_height, &regions, &blits); !s) return s;
  }
  canvas_.present();
  glViewport(0, 0, fb_width, fb_height);
  return Status::ok();
}

bool Frontend::ViewKey::same(const ViewKey& o) const {
  return view == o.view && track == o.track && frame == o.frame && width == o.width && height == o.height &&
         !frame_camera && !o.frame_camera && follow == o.follow && std::memcmp(&camera, &o.camera, sizeof camera) == 0;
}

}  // namespace p2m::studio
