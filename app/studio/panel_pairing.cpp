// The Pairing panel: end-effector correspondence, each side's chains with their roles and the
// dropped joints; dropping or restoring a joint re-pairs at once so the effect is visible.
#include <imgui.h>

#include <algorithm>

#include "app/studio/ui.h"

namespace p2m::studio {

namespace {

void side_tree(const char* label, const PairingSide& side, std::vector<std::string>* drops, bool* changed) {
  if (!ImGui::TreeNodeEx(label, ImGuiTreeNodeFlags_DefaultOpen)) return;
  for (const PairedChain& c : side.chains) {
    ImGui::PushID(c.role.c_str());
    if (ImGui::TreeNode(c.role.c_str(), "%s  (%zu joints)", c.role.c_str(), c.joints.size())) {
      for (const std::string& j : c.joints) {
        ImGui::PushID(j.c_str());
        if (ImGui::SmallButton("drop")) drops->push_back(j), *changed = true;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("drop %s and everything below it", j.c_str());
        ImGui::SameLine();
        ImGui::TextUnformatted(j.c_str());
        ImGui::PopID();
      }
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
  if (!side.dropped.empty()) ImGui::TextDisabled("dropped: %zu joints", side.dropped.size());
  for (const std::string& d : *drops) {
    ImGui::PushID(d.c_str());
    if (ImGui::SmallButton("restore")) {
      std::erase(*drops, d);
      *changed = true;
      ImGui::PopID();
      break;
    }
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.95f, 0.6f, 0.4f, 1), "%s (yours)", d.c_str());
    ImGui::PopID();
  }
  if (ImGui::TreeNode("automatically dropped")) {
    for (const std::string& d : side.dropped) ImGui::BulletText("%s", d.c_str());
    ImGui::TreePop();
  }
  ImGui::TreePop();
}

}  // namespace

void draw_pairing_panel(Studio& studio, const Rect& r) {
  if (begin_panel("Pairing", r)) {
    if (!studio.source || !studio.target) {
      ImGui::TextDisabled("Open a source and a target to pair them.");
    } else if (!studio.pairing) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.42f, 1));
      ImGui::TextWrapped("%s", studio.pairing_error.c_str());
      ImGui::PopStyleColor();
      if (!studio.pairing_edits.source_drop.empty() || !studio.pairing_edits.target_drop.empty())
        if (ImGui::Button("Undo my edits")) studio.set_pairing_edits({});
    } else {
      const PairingInfo& p = *studio.pairing;
      ImGui::Text("%zu end-effectors, %zu feet, %d slots", p.end_effectors.size(), p.feet.size(), p.final_slots);
      constexpr ImGuiTableFlags kTable = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
      if (ImGui::BeginTable("ee", 3, kTable)) {
        ImGui::TableSetupColumn("role");
        ImGui::TableSetupColumn("source");
        ImGui::TableSetupColumn("target");
        ImGui::TableHeadersRow();
        for (const Correspondence& c : p.end_effectors) {
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextUnformatted(c.role.c_str());
          ImGui::TableSetColumnIndex(1);
          ImGui::TextColored(ImVec4(0.5f, 0.7f, 1.0f, 1), "%s", c.source_joint.c_str());
          ImGui::TableSetColumnIndex(2);
          ImGui::TextColored(ImVec4(1.0f, 0.7f, 0.4f, 1), "%s", c.target_joint.c_str());
        }
        ImGui::EndTable();
      }
      PairingEdits edits = studio.pairing_edits;
      bool changed = false;
      side_tree("Source chains", p.source, &edits.source_drop, &changed);
      side_tree("Target chains", p.target, &edits.target_drop, &changed);
      if (changed) studio.set_pairing_edits(edits);
    }
  }
  end_panel();
}

}  // namespace p2m::studio
