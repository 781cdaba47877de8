// The Viewports panel: source and target side by side, each a texture drawn by SceneViews.
// Drag to orbit, right-drag to pan, wheel to zoom, double-click to frame; toggles for the mesh
// and the bones.
#include <imgui.h>

#include <cstdint>
#include <filesystem>

#include "app/studio/ui.h"

namespace p2m::studio {

namespace {

void one_view(Studio& studio, UiFrame& frame, int side, float width, float height) {
  const ClipView* v = studio.view(side == 0 ? Side::kSource : Side::kTarget);
  ImGui::BeginGroup();
  const ImVec4 colour = side == 0 ? ImVec4(0.45f, 0.65f, 1.0f, 1) : ImVec4(1.0f, 0.65f, 0.3f, 1);
  ImGui::TextColored(colour, side == 0 ? "SOURCE" : "TARGET");
  ImGui::SameLine();
  if (!v) {
    ImGui::TextDisabled(side == 0 ? "open a source clip" : "open a target pose set");
  } else if (side == 1 && studio.preview) {
    ImGui::Text("retargeted (step %d)", studio.training.preview_step());
  } else {
    ImGui::TextUnformatted(std::filesystem::path(v->clip->source).filename().string().c_str());
  }
  if (side == 1) {
    // What both viewports draw: a glTF clip's skinned mesh, its bones, or both. On the label's
    // line, small, so the images keep their height.
    ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(2, 0));
    ImGui::SameLine(0, 16);
    ImGui::Checkbox("mesh", &studio.show_mesh);
    ImGui::SameLine();
    ImGui::Checkbox("bones", &studio.show_bones);
    ImGui::PopStyleVar();
  }
  const float image_h = std::max(1.0f, height - ImGui::GetTextLineHeightWithSpacing());
  const int w = static_cast<int>(width), h = static_cast<int>(image_h);
  frame.viewport[side] = {w, h};
  const auto texture = reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(frame.viewport_texture[side]));
  const float top_v = frame.viewport_top_down ? 0.0f : 1.0f;
  ImGui::Image(texture, ImVec2(static_cast<float>(w), static_cast<float>(h)), ImVec2(0, top_v), ImVec2(1, 1 - top_v));
  if (ImGui::IsItemHovered()) {
    const ImGuiIO& io = ImGui::GetIO();
    render::Camera& cam = studio.camera[side];
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) cam.orbit(-io.MouseDelta.x * 0.01f, io.MouseDelta.y * 0.01f);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right)) cam.pan(-io.MouseDelta.x / image_h, io.MouseDelta.y / image_h);
    if (io.MouseWheel != 0) cam.zoom(io.MouseWheel > 0 ? 1.1f : 1 / 1.1f);
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) studio.frame_camera[side] = true;
  }
  ImGui::EndGroup();
}

}  // namespace

void draw_viewports_panel(Studio& studio, UiFrame& frame, const Rect& r) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
  if (begin_panel("Viewports", r)) {
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float gap = 4;
    const float w = std::max(1.0f, (avail.x - gap) * 0.5f);
    one_view(studio, frame, 0, w, avail.y);
    ImGui::SameLine(0, gap);
    one_view(studio, frame, 1, w, avail.y);
  } else {
    frame.viewport[0] = frame.viewport[1] = {};
  }
  end_panel();
  ImGui::PopStyleVar();
}

}  // namespace p2m::studio
