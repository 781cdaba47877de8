// The studio's look: a dark, low-contrast theme with one blue accent, square docked panels.
#include <imgui.h>

#include "app/studio/ui.h"

namespace p2m::studio {

void apply_theme() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0;
  s.ChildRounding = 2;
  s.FrameRounding = 2;
  s.GrabRounding = 2;
  s.PopupRounding = 2;
  s.ScrollbarRounding = 2;
  s.TabRounding = 2;
  s.WindowBorderSize = 1;
  s.FrameBorderSize = 0;
  s.WindowPadding = ImVec2(8, 6);
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(6, 4);
  s.WindowTitleAlign = ImVec2(0.0f, 0.5f);
  ImVec4* c = s.Colors;
  const ImVec4 bg(0.125f, 0.13f, 0.145f, 1), panel(0.15f, 0.155f, 0.17f, 1), frame(0.2f, 0.21f, 0.235f, 1);
  const ImVec4 accent(0.26f, 0.52f, 0.9f, 1), accent_dim(0.2f, 0.38f, 0.64f, 1);
  c[ImGuiCol_WindowBg] = panel;
  c[ImGuiCol_ChildBg] = bg;
  c[ImGuiCol_PopupBg] = ImVec4(0.11f, 0.115f, 0.13f, 0.98f);
  c[ImGuiCol_Border] = ImVec4(0.07f, 0.07f, 0.08f, 1);
  c[ImGuiCol_FrameBg] = frame;
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.25f, 0.27f, 0.3f, 1);
  c[ImGuiCol_FrameBgActive] = ImVec4(0.28f, 0.3f, 0.34f, 1);
  // Title bars: one colour whether focused or not, so headless pictures are stable.
  c[ImGuiCol_TitleBg] = ImVec4(0.09f, 0.095f, 0.105f, 1);
  c[ImGuiCol_TitleBgActive] = c[ImGuiCol_TitleBg];
  c[ImGuiCol_TitleBgCollapsed] = c[ImGuiCol_TitleBg];
  c[ImGuiCol_MenuBarBg] = ImVec4(0.09f, 0.095f, 0.105f, 1);
  c[ImGuiCol_Button] = ImVec4(0.22f, 0.235f, 0.265f, 1);
  c[ImGuiCol_ButtonHovered] = accent_dim;
  c[ImGuiCol_ButtonActive] = accent;
  c[ImGuiCol_Header] = ImVec4(0.22f, 0.3f, 0.42f, 1);
  c[ImGuiCol_HeaderHovered] = accent_dim;
  c[ImGuiCol_HeaderActive] = accent;
  c[ImGuiCol_CheckMark] = accent;
  c[ImGuiCol_SliderGrab] = accent_dim;
  c[ImGuiCol_SliderGrabActive] = accent;
  c[ImGuiCol_Separator] = ImVec4(0.24f, 0.25f, 0.28f, 1);
  c[ImGuiCol_Text] = ImVec4(0.86f, 0.87f, 0.89f, 1);
  c[ImGuiCol_TextDisabled] = ImVec4(0.5f, 0.52f, 0.56f, 1);
  c[ImGuiCol_PlotHistogram] = accent_dim;  // progress bars
  c[ImGuiCol_PlotLines] = accent;
  c[ImGuiCol_TableHeaderBg] = ImVec4(0.18f, 0.19f, 0.215f, 1);
  c[ImGuiCol_TableRowBgAlt] = ImVec4(1, 1, 1, 0.03f);
}

}  // namespace p2m::studio
