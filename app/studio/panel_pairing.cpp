// The Pairing panel: end-effector correspondence (each role's end choosable on either side), each
// side's chains with their roles and the dropped joints; any edit re-pairs at once, a refusal
// shows with the file and chains at fault.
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

// The joint a role's chain ends at, chosen from the file's joints; a choice becomes an override.
bool ee_combo(const char* id, const std::string& role, const std::string& current, const std::vector<std::string>& joints,
              ImVec4 colour, std::vector<std::pair<std::string, std::string>>* overrides) {
  bool changed = false;
  ImGui::PushStyleColor(ImGuiCol_Text, colour);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo(id, current.c_str())) {
    for (const std::string& j : joints) {
      if (ImGui::Selectable(j.c_str(), j == current) && j != current) {
        std::erase_if(*overrides, [&](const auto& o) { return o.first == role; });
        overrides->emplace_back(role, j);
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  ImGui::PopStyleColor();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("end the %s chain at another joint", role.c_str());
  return changed;
}

// The user's end-effector overrides of one side, each with a button to take it back.
bool override_list(const char* side, std::vector<std::pair<std::string, std::string>>* overrides) {
  for (size_t i = 0; i < overrides->size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    ImGui::PushID(side);
    const bool reset = ImGui::SmallButton("automatic");
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.95f, 0.6f, 0.4f, 1), "%s %s ends at %s (yours)", side, (*overrides)[i].first.c_str(),
                       (*overrides)[i].second.c_str());
    ImGui::PopID();
    ImGui::PopID();
    if (reset) {
      overrides->erase(overrides->begin() + static_cast<std::ptrdiff_t>(i));
      return true;
    }
  }
  return false;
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
      // The refusal names the file whose chains cannot be matched and lists them; an edit of
      // the user's may be the cause.
      if (!(studio.pairing_edits == PairingEdits{}))
        if (ImGui::Button("Undo my edits")) studio.set_pairing_edits({});
    } else {
      const PairingInfo& p = *studio.pairing;
      ImGui::Text("%zu end-effectors, %zu feet, %d slots", p.end_effectors.size(), p.feet.size(), p.final_slots);
      constexpr ImGuiTableFlags kTable = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
      PairingEdits edits = studio.pairing_edits;
      bool changed = false;
      // Each role's end on either side can be set to any joint of the file: that moves the role to
      // the chain running from the body down to that joint (retarget::SideOptions::ee_map).
      if (ImGui::BeginTable("ee", 3, kTable)) {
        ImGui::TableSetupColumn("role");
        ImGui::TableSetupColumn("source");
        ImGui::TableSetupColumn("target");
        ImGui::TableHeadersRow();
        for (const Correspondence& c : p.end_effectors) {
          ImGui::PushID(c.role.c_str());
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextUnformatted(c.role.c_str());
          ImGui::TableSetColumnIndex(1);
          changed |= ee_combo("##source", c.role, c.source_joint, p.source.joints, ImVec4(0.5f, 0.7f, 1.0f, 1), &edits.source_ee);
          ImGui::TableSetColumnIndex(2);
          changed |= ee_combo("##target", c.role, c.target_joint, p.target.joints, ImVec4(1.0f, 0.7f, 0.4f, 1), &edits.target_ee);
          ImGui::PopID();
        }
        ImGui::EndTable();
      }
      changed |= override_list("source", &edits.source_ee);
      changed |= override_list("target", &edits.target_ee);
      side_tree("Source chains", p.source, &edits.source_drop, &changed);
      side_tree("Target chains", p.target, &edits.target_drop, &changed);
      if (changed) studio.set_pairing_edits(edits);
    }
  }
  end_panel();
}

}  // namespace p2m::studio
