// The Training panel: variant, budget and threads; start/pause/resume/stop; save/load a model;
// progress; and the loss curves per term, updated from the worker's snapshots every frame.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>

#include "app/studio/ui.h"
#include "retarget/iteration.h"

namespace p2m::studio {

namespace {

const ImU32 kTermColours[] = {IM_COL32(240, 120, 120, 255), IM_COL32(240, 170, 90, 255), IM_COL32(110, 200, 120, 255),
                              IM_COL32(120, 200, 200, 255), IM_COL32(120, 160, 250, 255), IM_COL32(170, 130, 250, 255),
                              IM_COL32(250, 220, 90, 255),  IM_COL32(235, 235, 235, 255), IM_COL32(200, 110, 160, 255),
                              IM_COL32(150, 150, 150, 255), IM_COL32(255, 150, 200, 255), IM_COL32(140, 110, 90, 255),
                              IM_COL32(110, 130, 110, 255), IM_COL32(90, 200, 255, 255)};

// Each term on its own scale (min..max over the run), so every curve's shape is readable at once;
// the legend gives the latest value.
void loss_plot(const LossHistory& h, std::vector<bool>& shown) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float legend_w = 158;
  const float w = std::max(40.0f, avail.x - legend_w), hgt = std::max(30.0f, avail.y);
  const ImVec2 p1(p0.x + w, p0.y + hgt);
  dl->AddRectFilled(p0, p1, IM_COL32(22, 23, 27, 255), 2);
  for (int g = 1; g < 4; ++g) dl->AddLine(ImVec2(p0.x, p0.y + hgt * g / 4), ImVec2(p1.x, p0.y + hgt * g / 4), IM_COL32(45, 47, 54, 255));
  const int n = static_cast<int>(h.steps.size());
  if (n == 0) {
    const char* text = "loss curves appear when training runs";
    const ImVec2 ts = ImGui::CalcTextSize(text);
    dl->AddText(ImVec2(p0.x + (w - ts.x) * 0.5f, p0.y + (hgt - ts.y) * 0.5f), IM_COL32(120, 124, 132, 255), text);
  }
  for (size_t t = 0; t < h.values.size() && n > 1; ++t) {
    if (!shown[t]) continue;
    const std::vector<float>& v = h.values[t];
    float lo = 1e30f, hi = -1e30f;
    for (float x : v)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    if (!(hi >= lo)) continue;
    const float span = std::max(hi - lo, 1e-12f);
    // At most one point per pixel column (the minimum and maximum of each column would be better; the mean reads well enough).
    const int cols = std::max(2, std::min(n, static_cast<int>(w)));
    std::vector<ImVec2> pts;
    pts.reserve(static_cast<size_t>(cols));
    for (int c = 0; c < cols; ++c) {
      const int a = static_cast<int>(static_cast<long long>(c) * n / cols), b = std::max(a + 1, static_cast<int>(static_cast<long long>(c + 1) * n / cols));
      double sum = 0;
      int cnt = 0;
      for (int i = a; i < b && i < n; ++i)
        if (std::isfinite(v[i])) sum += v[i], ++cnt;
      if (!cnt) continue;
      const float y = static_cast<float>((sum / cnt - lo) / span);
      pts.emplace_back(p0.x + w * c / (cols - 1), p1.y - 3 - (hgt - 6) * y);
    }
    if (pts.size() > 1) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), kTermColours[t % 14], ImDrawFlags_None, 1.4f);
  }
  ImGui::Dummy(ImVec2(w, hgt));
  ImGui::SameLine();
  ImGui::BeginChild("legend", ImVec2(legend_w - 8, hgt));
  for (size_t t = 0; t < h.names.size(); ++t) {
    ImGui::PushID(static_cast<int>(t));
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(kTermColours[t % 14]));
    bool on = shown[t];
    char label[64];
    if (n > 0) std::snprintf(label, sizeof label, "%s %.3g", h.names[t].c_str(), h.values[t].back());
    else std::snprintf(label, sizeof label, "%s", h.names[t].c_str());
    if (ImGui::Checkbox(label, &on)) shown[t] = on;
    ImGui::PopStyleColor();
    ImGui::PopID();
  }
  ImGui::EndChild();
}

}  // namespace

void draw_training_panel(Studio& studio, const Rect& r) {
  if (begin_panel("Training", r)) {
    TrainingSession& t = studio.training;
    Settings& s = studio.settings;
    const bool busy = t.busy();
    ImGui::BeginDisabled(busy);
    const char* variants[retarget::kVariantCount];
    int variant = 0;
    for (int i = 0; i < retarget::kVariantCount; ++i) {
      variants[i] = retarget::kVariantNames[i].name;
      if (s.variant == variants[i]) variant = i;
    }
    ImGui::SetNextItemWidth(100);
    if (ImGui::Combo("##variant", &variant, variants, retarget::kVariantCount)) s.variant = variants[variant];
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    ImGui::InputInt("steps", &s.train_steps, 100, 1000);
    s.train_steps = std::clamp(s.train_steps, 1, 10000000);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    ImGui::InputInt("threads", &s.compute_threads, 1, 1);
    s.compute_threads = std::clamp(s.compute_threads, 0, 64);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("compute threads of the worker; 0 = every core (%d here)", studio.threads_for_training());
    ImGui::EndDisabled();

    ImGui::BeginDisabled(busy || !studio.source || !studio.target);
    if (ImGui::Button("Start")) studio.start_training();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(t.state() != SessionState::kRunning && t.state() != SessionState::kPaused);
    if (t.state() == SessionState::kPaused) {
      if (ImGui::Button("Resume")) t.resume();
    } else if (ImGui::Button("Pause")) {
      t.pause();
    }
    ImGui::SameLine();
    if (ImGui::Button("Stop")) t.stop();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::SetNextItemWidth(std::max(60.0f, ImGui::GetContentRegionAvail().x - 100));
    ImGui::InputText("##model", &s.model_path);
    ImGui::SameLine();
    ImGui::BeginDisabled(!t.has_trainer() || busy);
    if (ImGui::Button("Save")) studio.save_model(s.model_path);
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(busy);
    if (ImGui::Button("Load")) studio.load_model(s.model_path);
    ImGui::EndDisabled();

    const float progress = t.total_steps() > 0 ? static_cast<float>(t.step()) / static_cast<float>(t.total_steps()) : 0.0f;
    char overlay[160];
    const double eta = t.steps_per_s() > 0 ? (t.total_steps() - t.step()) / t.steps_per_s() : 0;
    std::snprintf(overlay, sizeof overlay, "%s  %d/%d  %.2f steps/s  ETA %.0f s", session_state_name(t.state()), t.step(),
                  t.total_steps(), t.steps_per_s(), eta);
    ImGui::ProgressBar(progress, ImVec2(-1, 0), overlay);
    if (t.state() == SessionState::kFailed) ImGui::TextColored(ImVec4(1, 0.45f, 0.42f, 1), "%s", t.message().c_str());
    std::vector<bool>& shown = studio.ui.loss_shown;
    if (shown.size() != t.losses().names.size()) {
      shown.assign(t.losses().names.size(), false);
      for (size_t i = 0; i < shown.size(); ++i) {
        // names are retarget::kLossTerms' labels, in its order
        shown[i] = i < std::size(retarget::kLossTerms) && retarget::kLossTerms[i].plotted;
      }
    }
    loss_plot(t.losses(), shown);
  }
  end_panel();
}

}  // namespace p2m::studio
