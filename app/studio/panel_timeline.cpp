// The Timeline panel: transport (play/pause, frame steps, loop, speed), the scrub bar, and one
// contact strip per foot for the source (blue) and the retargeted target (orange) with their
// disagreements in red underneath. Clicking a strip seeks there.
#include <imgui.h>

#include <algorithm>

#include "app/studio/ui.h"

namespace p2m::studio {

namespace {

// Filled runs of `labels` (per source frame) across [x0, x0 + w).
void strip_row(ImDrawList* dl, const std::vector<unsigned char>& labels, float x0, float y0, float w, float h, ImU32 on) {
  const int n = static_cast<int>(labels.size());
  dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x0 + w, y0 + h), IM_COL32(30, 32, 37, 255));
  for (int f = 0; f < n;) {
    if (!labels[f]) {
      ++f;
      continue;
    }
    int e = f;
    while (e < n && labels[e]) ++e;
    dl->AddRectFilled(ImVec2(x0 + w * f / n, y0), ImVec2(std::max(x0 + w * e / n, x0 + w * f / n + 1), y0 + h), on);
    f = e;
  }
}

void contact_strips(Studio& studio) {
  const ContactStrips& s = studio.strips;
  if (s.frames <= 0) {
    ImGui::TextDisabled("contact strips appear once a source is open");
    return;
  }
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float label_w = 88, row_h = 7, gap = 3;
  const bool have_target = std::any_of(s.target.begin(), s.target.end(), [](const auto& t) { return !t.empty(); });
  for (size_t r = 0; r < s.labels.size(); ++r) {
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x - label_w;
    ImGui::TextUnformatted(s.labels[r].c_str());
    if (!s.target[r].empty()) {
      ImGui::SetCursorScreenPos(ImVec2(p.x, p.y + ImGui::GetTextLineHeight()));
      ImGui::TextDisabled("%d differ", s.disagreements(static_cast<int>(r)));
    }
    const float x0 = p.x + label_w;
    strip_row(dl, s.source[r], x0, p.y, w, row_h, IM_COL32(80, 140, 235, 255));
    std::vector<unsigned char> differ(static_cast<size_t>(s.frames), 0);
    if (!s.target[r].empty()) {
      strip_row(dl, s.target[r], x0, p.y + row_h + 1, w, row_h, IM_COL32(240, 145, 60, 255));
      for (int f = 0; f < s.frames; ++f) differ[f] = s.source[r][f] != s.target[r][f];
      strip_row(dl, differ, x0, p.y + 2 * row_h + 2, w, 3, IM_COL32(230, 70, 60, 255));
    }
    const float h = have_target ? 2 * row_h + 5 : row_h;
    const float block_h = std::max(h, ImGui::GetTextLineHeight() * (s.target[r].empty() ? 1.0f : 2.0f)) + gap;
    ImGui::SetCursorScreenPos(ImVec2(x0, p.y));
    ImGui::InvisibleButton(("strip" + std::to_string(r)).c_str(), ImVec2(std::max(1.0f, w), block_h));
    if (ImGui::IsItemActive()) {
      const float u = (ImGui::GetIO().MousePos.x - x0) / std::max(1.0f, w);
      studio.playback.seek_frame(static_cast<int>(u * s.frames));
      studio.playback.pause();
    }
    const float px = x0 + w * (studio.playback.frame() + 0.5f) / s.frames;
    dl->AddLine(ImVec2(px, p.y - 1), ImVec2(px, p.y + h + 1), IM_COL32(255, 255, 255, 220), 1.0f);
    ImGui::SetCursorScreenPos(ImVec2(p.x, p.y + block_h));
  }
  if (!have_target) ImGui::TextDisabled("target strips appear with the first retargeted preview");
}

}  // namespace

void draw_timeline_panel(Studio& studio, const Rect& r) {
  if (begin_panel("Timeline", r)) {
    Playback& pb = studio.playback;
    const bool have = pb.frame_count() > 0;
    ImGui::BeginDisabled(!have);
    if (ImGui::Button("|<")) pb.seek_frame(0);
    ImGui::SameLine();
    if (ImGui::Button("<")) pb.step(-1);
    ImGui::SameLine();
    if (ImGui::Button(pb.playing() ? "Pause" : "Play", ImVec2(52, 0))) pb.toggle();
    ImGui::SameLine();
    if (ImGui::Button(">")) pb.step(1);
    ImGui::SameLine();
    if (ImGui::Button(">|")) pb.seek_frame(pb.frame_count() - 1);
    ImGui::SameLine();
    ImGui::Checkbox("Loop", &pb.loop);
    ImGui::SameLine();
    float speed = static_cast<float>(pb.speed);
    ImGui::SetNextItemWidth(110);
    if (ImGui::SliderFloat("##speed", &speed, 0.1f, 4.0f, "speed %.2fx", ImGuiSliderFlags_Logarithmic)) pb.speed = speed;
    ImGui::SameLine();
    ImGui::Text("%.2f / %.2f s", pb.time_s(), pb.duration_s());
    int frame = pb.frame();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::SliderInt("##frame", &frame, 0, std::max(0, pb.frame_count() - 1), "frame %d")) {
      pb.seek_frame(frame);
      pb.pause();
    }
    ImGui::EndDisabled();
    ImGui::Separator();
    if (ImGui::BeginChild("strips")) contact_strips(studio);
    ImGui::EndChild();
  }
  end_panel();
}

}  // namespace p2m::studio
