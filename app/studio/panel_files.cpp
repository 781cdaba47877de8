// The Files panel: source and target by path field, recent files, drop hint, export, screenshot.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <cstdio>
#include <filesystem>

#include "app/studio/ui.h"

namespace p2m::studio {

namespace {

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// One row: "Source  [path field] [Open]"; the field remembers what was typed between frames.
void open_row(const char* label, std::string* field, bool loaded, const std::string& current, Side side, Studio& studio) {
  ImGui::PushID(label);
  ImGui::TextUnformatted(label);
  ImGui::SameLine(62);
  if (loaded) ImGui::TextColored(ImVec4(0.55f, 0.8f, 0.55f, 1), "%s", file_name(current).c_str());
  else ImGui::TextDisabled("none");
  ImGui::SetNextItemWidth(-52);
  const bool enter = ImGui::InputTextWithHint("##path", "path to .bvh / .gltf / .glb", field, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Open") || enter) && !field->empty()) studio.request_open(side, *field);
  ImGui::PopID();
}

// "[path] [.glb|.bvh] [Export]": the path's extension picks the format; the toggle swaps it.
void export_row(Studio& studio) {
  std::string& path = studio.settings.export_path;
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool gltf = ext == ".glb" || ext == ".gltf";
  ImGui::SetNextItemWidth(-100);
  ImGui::InputText("##export", &path);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip(".glb / .gltf: the target's own asset (or a proxy character) animated; .bvh: the skeleton");
  ImGui::SameLine();
  if (ImGui::SmallButton(gltf ? "glb" : "bvh")) path = std::filesystem::path(path).replace_extension(gltf ? ".bvh" : ".glb").string();
  ImGui::SameLine();
  ImGui::BeginDisabled(!studio.preview.has_value());
  if (ImGui::Button("Export", ImVec2(-1, 0))) studio.export_retargeted(path);
  ImGui::EndDisabled();
}

}  // namespace

void draw_files_panel(Studio& studio, const Rect& r) {
  std::string& source_field = studio.ui.source_field;
  std::string& target_field = studio.ui.target_field;
  if (source_field.empty()) source_field = studio.settings.source_path;
  if (target_field.empty()) target_field = studio.settings.target_path;
  if (begin_panel("Files", r)) {
    open_row("Source", &source_field, studio.source.has_value(), studio.source ? studio.source->path : "", Side::kSource, studio);
    open_row("Target", &target_field, studio.target.has_value(), studio.target ? studio.target->path : "", Side::kTarget, studio);
    // Loads in flight (worker threads): one bar each, so a big file shows it is coming.
    for (const auto& load : studio.loads()) {
      char overlay[160];
      std::snprintf(overlay, sizeof overlay, "%s %s  %.0f%%  %.1f s", load->kind() == FileLoad::Kind::kSource ? "source" : "target",
                    file_name(load->path()).c_str(), 100.0 * load->fraction(), load->elapsed_s());
      ImGui::ProgressBar(load->fraction(), ImVec2(-1, 0), overlay);
    }
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("Drop files on the window: left half = source, right half = target.");
    ImGui::PopStyleColor();
    ImGui::Separator();
    ImGui::TextUnformatted("Recent");
    if (ImGui::BeginChild("recent", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2.2f), true)) {
      for (const std::string& path : std::vector<std::string>(studio.settings.recent)) {
        ImGui::PushID(path.c_str());
        if (ImGui::SmallButton("S")) studio.request_open(Side::kSource, path), source_field = path;
        ImGui::SameLine();
        if (ImGui::SmallButton("T")) studio.request_open(Side::kTarget, path), target_field = path;
        ImGui::SameLine();
        ImGui::TextUnformatted(file_name(path).c_str());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", path.c_str());
        ImGui::PopID();
      }
      if (studio.settings.recent.empty()) ImGui::TextDisabled("no recent files");
    }
    ImGui::EndChild();
    export_row(studio);
    ImGui::SetNextItemWidth(-100);
    ImGui::InputText("##shot", &studio.settings.screenshot_path);
    ImGui::SameLine();
    if (ImGui::Button("Screenshot", ImVec2(-1, 0))) studio.screenshot_request = studio.settings.screenshot_path;
  }
  end_panel();
}

}  // namespace p2m::studio
