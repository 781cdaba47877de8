// The Log panel: every message of the session, errors in red, newest at the bottom.
#include <imgui.h>

#include "app/studio/ui.h"

namespace p2m::studio {

void draw_log_panel(Studio& studio, const Rect& r) {
  char title[64];
  std::snprintf(title, sizeof title, "Log (%d errors)###Log", studio.log.error_count());
  if (begin_panel(title, r)) {
    if (ImGui::SmallButton("Clear")) studio.log.clear();
    ImGui::BeginChild("lines", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
    for (const LogEntry& e : studio.log.entries()) {
      const ImVec4 colour = e.level == LogLevel::kError     ? ImVec4(1.0f, 0.45f, 0.42f, 1)
                            : e.level == LogLevel::kWarning ? ImVec4(0.95f, 0.78f, 0.35f, 1)
                                                            : ImVec4(0.7f, 0.72f, 0.76f, 1);
      ImGui::PushStyleColor(ImGuiCol_Text, colour);
      ImGui::TextWrapped("%s", e.text.c_str());
      ImGui::PopStyleColor();
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 4) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
  }
  end_panel();
}

}  // namespace p2m::studio
