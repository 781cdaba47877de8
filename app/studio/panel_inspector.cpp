// The Inspector panel: one skeleton's joints (as a tree by depth), the selected joint's channels,
// local rotation and world position at the current frame, the analysis, and both root paths seen
// from above.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/studio/ui.h"
#include "engine/kinematics.h"

namespace p2m::studio {

namespace {

int depth_of(const engine::Skeleton& k, int j) {
  int d = 0;
  for (int p = k.parent(j); p >= 0; p = k.parent(p)) ++d;
  return d;
}

int frame_now(const Studio& studio, Side side, const ClipView& v) {
  return side == Side::kSource ? studio.playback.frame() : frame_of(v, studio.playback.time_s());
}

// Top-down root paths of both sides on one square, each normalized to its own extent.
void trajectory_map(const Studio& studio, float size) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 p1(p0.x + size, p0.y + size * 0.6f);
  dl->AddRectFilled(p0, p1, IM_COL32(24, 25, 29, 255), 2);
  dl->AddRect(p0, p1, IM_COL32(60, 62, 70, 255), 2);
  for (int side = 0; side < 2; ++side) {
    const ClipView* v = studio.view(side == 0 ? Side::kSource : Side::kTarget);
    if (!v || v->track.root_path.empty()) continue;
    const auto& path = v->track.root_path;
    float lo_x = 1e30f, hi_x = -1e30f, lo_z = 1e30f, hi_z = -1e30f;
    for (const auto& q : path) lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x), lo_z = std::min(lo_z, q.z), hi_z = std::max(hi_z, q.z);
    const float span = std::max({hi_x - lo_x, hi_z - lo_z, 1e-3f});
    const float half = side == 0 ? 0.0f : 0.5f;  // source left half, target right half
    const float cell_w = size * 0.5f - 8, cell_h = size * 0.6f - 8;
    const float scale = std::min(cell_w, cell_h) / span;
    auto to_screen = [&](const glm::vec3& q) {
      return ImVec2(p0.x + size * half + 4 + cell_w * 0.5f + (q.x - (lo_x + hi_x) * 0.5f) * scale,
                    p0.y + 4 + cell_h * 0.5f + (q.z - (lo_z + hi_z) * 0.5f) * scale);
    };
    std::vector<ImVec2> pts;
    const size_t stride = std::max<size_t>(1, path.size() / 400);
    for (size_t i = 0; i < path.size(); i += stride) pts.push_back(to_screen(path[i]));
    const ImU32 col = side == 0 ? IM_COL32(90, 150, 240, 255) : IM_COL32(240, 150, 70, 255);
    if (pts.size() > 1) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col, ImDrawFlags_None, 1.5f);
    const int f = frame_now(studio, side == 0 ? Side::kSource : Side::kTarget, *v);
    dl->AddCircleFilled(to_screen(path[std::min<size_t>(f, path.size() - 1)]), 3.5f, IM_COL32(255, 255, 255, 255));
  }
  ImGui::Dummy(ImVec2(size, size * 0.6f));
}

}  // namespace

void draw_inspector_panel(Studio& studio, const Rect& r) {
  if (begin_panel("Inspector", r)) {
    int side = studio.inspect_side == Side::kSource ? 0 : 1;
    ImGui::RadioButton("Source", &side, 0);
    ImGui::SameLine();
    ImGui::RadioButton("Target", &side, 1);
    studio.inspect_side = side == 0 ? Side::kSource : Side::kTarget;
    const ClipView* v = studio.view(studio.inspect_side);
    if (!v) {
      ImGui::TextDisabled("nothing open on this side");
    } else {
      const engine::Skeleton& k = v->clip->skeleton;
      const engine::SkeletonAnalysis& a = v->analysis;
      studio.selected_joint = std::clamp(studio.selected_joint, 0, k.joint_count() - 1);
      ImGui::Text("%d joints, up %s, H %.3g %s", k.joint_count(), a.up == engine::UpAxis::Y ? "Y" : "Z", a.height,
                  a.units_guess.c_str());
      ImGui::Text("%zu end-effectors, %zu feet", a.end_effectors.size(), a.feet.size());
      ImGui::TextUnformatted("Root paths (top view)");
      trajectory_map(studio, ImGui::GetContentRegionAvail().x);
      const float details_h = ImGui::GetTextLineHeightWithSpacing() * 6.5f;
      if (ImGui::BeginChild("joints", ImVec2(0, -details_h), true)) {
        for (int j = 0; j < k.joint_count(); ++j) {
          const bool foot = std::find(a.feet.begin(), a.feet.end(), j) != a.feet.end();
          ImGui::Indent(static_cast<float>(depth_of(k, j)) * 8.0f);
          char label[160];
          std::snprintf(label, sizeof label, "%s%s##j%d", k.name(j).c_str(), foot ? "  [foot]" : "", j);
          if (ImGui::Selectable(label, studio.selected_joint == j)) studio.selected_joint = j;
          ImGui::Unindent(static_cast<float>(depth_of(k, j)) * 8.0f);
        }
      }
      ImGui::EndChild();
      const int j = studio.selected_joint;
      const int f = frame_now(studio, studio.inspect_side, *v);
      const engine::Motion& m = v->clip->motion;
      const engine::WorldPose pose = engine::world_pose(k, m, f);
      const auto euler = engine::to_euler_deg(k.rotation_order(j), engine::to_matrix(m.rotation(f, j)));
      ImGui::Text("%s  (parent %s)", k.name(j).c_str(), k.parent(j) >= 0 ? k.name(k.parent(j)).c_str() : "none");
      std::string channels;
      for (engine::Channel c : k.channels(j)) channels += std::string(engine::channel_name(c)) + " ";
      ImGui::TextDisabled("channels: %s", channels.empty() ? "none" : channels.c_str());
      ImGui::Text("frame %d  local rot %s: %.1f %.1f %.1f deg", f, engine::euler_order_name(k.rotation_order(j)), euler[0],
                  euler[1], euler[2]);
      const engine::Vec3 t = m.translation(f, j), w = pose.positions[j];
      ImGui::Text("local pos %.2f %.2f %.2f", t.x, t.y, t.z);
      ImGui::Text("world pos %.2f %.2f %.2f", w.x, w.y, w.z);
    }
  }
  end_panel();
}

}  // namespace p2m::studio
