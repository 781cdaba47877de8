// The frame's UI: the main menu, then every panel at its place in the fixed layout.
#include <imgui.h>

#include "app/studio/ui.h"

namespace p2m::studio {

bool begin_panel(const char* title, const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h), ImGuiCond_Always);
  constexpr ImGuiWindowFlags kFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                      ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
  return ImGui::Begin(title, nullptr, kFlags);
}

void end_panel() { ImGui::End(); }

namespace {

void draw_menu(Studio& studio, UiFrame& frame) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::BeginMenu("Open recent", !studio.settings.recent.empty())) {
      for (const std::string& path : std::vector<std::string>(studio.settings.recent)) {
        ImGui::PushID(path.c_str());
        if (ImGui::MenuItem(("Source: " + path).c_str())) studio.request_open(Side::kSource, path);
        if (ImGui::MenuItem(("Target: " + path).c_str())) studio.request_open(Side::kTarget, path);
        ImGui::PopID();
      }
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Export retargeted clip (.bvh/.glb)", nullptr, false, studio.preview.has_value()))
      studio.export_retargeted(studio.settings.export_path);
    if (ImGui::MenuItem("Screenshot")) studio.screenshot_request = studio.settings.screenshot_path;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) frame.quit = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::SliderInt("left column", &studio.settings.left_width, 160, 600);
    ImGui::SliderInt("right column", &studio.settings.right_width, 160, 600);
    ImGui::SliderInt("bottom row", &studio.settings.bottom_height, 120, 600);
    ImGui::MenuItem("Follow skeletons", nullptr, &studio.follow_camera);
    if (ImGui::MenuItem("Frame both viewports")) studio.frame_camera[0] = studio.frame_camera[1] = true;
    ImGui::EndMenu();
  }
  // Right-aligned status: training state and UI rate.
  char status[200];
  std::snprintf(status, sizeof status, "%straining: %s %d/%d   UI %.0f fps", studio.loading() ? "loading...   " : "",
                session_state_name(studio.training.state()), studio.training.step(), studio.training.total_steps(), frame.ui_fps);
  const float w = ImGui::CalcTextSize(status).x;
  ImGui::SameLine(ImGui::GetWindowWidth() - w - 12);
  ImGui::TextDisabled("%s", status);
  ImGui::EndMainMenuBar();
}

}  // namespace

void draw_ui(Studio& studio, UiFrame& frame) {
  draw_menu(studio, frame);
  const ImGuiIO& io = ImGui::GetIO();
  const float menu_h = ImGui::GetFrameHeight();
  frame.layout = compute_layout(io.DisplaySize.x, io.DisplaySize.y, menu_h, studio.settings.left_width,
                                studio.settings.right_width, studio.settings.bottom_height);
  const Layout& l = frame.layout;
  draw_files_panel(studio, l.files);
  draw_pairing_panel(studio, l.pairing);
  draw_log_panel(studio, l.log);
  draw_viewports_panel(studio, frame, l.viewports);
  draw_inspector_panel(studio, l.inspector);
  draw_timeline_panel(studio, l.timeline);
  draw_training_panel(studio, l.training);
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space)) && !io.WantTextInput) studio.playback.toggle();
}

}  // namespace p2m::studio
