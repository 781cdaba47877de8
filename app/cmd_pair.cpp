// `p2m pair`: the pairing `p2m train` would use (roles, dropped joints, end-effector map, slots at
// each pooling level), without training, so a user checks it before a long run.
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "app/cli_json.h"
#include "app/cli_pairing_options.h"
#include "app/command.h"
#include "engine/clip_io.h"
#include "retarget/pairing.h"

namespace p2m::app {
namespace {

using namespace p2m::retarget;

Json side_json(const SidePairing& s, const std::vector<Role>& foot_roles, const std::vector<int>& slots) {
  const engine::Skeleton& k = s.reduced.skeleton;
  Json j;
  j["file"] = s.source;
  j["root"] = k.name(0);
  j["up_axis"] = s.up == engine::UpAxis::Y ? "Y" : "Z";
  j["height"] = s.height;
  j["leg_length"] = s.leg_length;
  j["joints_kept"] = k.joint_count();
  j["chains"] = Json::array();
  for (const RoleChain& c : s.chains) {
    std::vector<std::string> names;
    for (int r : c.joints) names.push_back(k.name(r));
    j["chains"].push_back({{"role", role_name(c.role)}, {"joints", names}});
  }
  std::vector<std::string> feet;
  for (size_t i = 0; i < s.feet.size() && i < foot_roles.size(); ++i) feet.push_back(k.name(s.feet[i]));
  j["feet"] = feet;
  j["dropped"] = s.dropped;
  j["level_slots"] = slots;
  return j;
}

std::string slot_line(const std::vector<int>& slots) {
  std::string s;
  for (size_t i = 0; i < slots.size(); ++i) s += (i ? " -> " : "") + std::to_string(slots[i]);
  return s;
}

struct PairArgs {
  std::vector<std::string> sources, targets;
  bool json = false;
  PairingArgs pairing;
};

int run_pair(const PairArgs& args) {
  const std::vector<std::string>& sources = args.sources;
  const std::vector<std::string>& targets = args.targets;
  const PairingOptions options = pairing_options(args.pairing);
  // Loaded as `p2m train` loads them: source clips, and every pose source of each target file.
  std::vector<engine::Clip> source_clips, target_poses;
  for (const std::string& p : sources) {
    auto c = engine::load_clip(p);
    if (!c) return report_error(c.message());
    source_clips.push_back(std::move(*c));
  }
  for (const std::string& p : targets) {
    auto c = engine::load_pose_sources(p);
    if (!c) return report_error(c.message());
    for (engine::Clip& clip : *c) target_poses.push_back(std::move(clip));
  }
  auto p = pair_skeletons(source_clips, target_poses, options);
  if (!p) return report_error(p.message());

  const engine::Skeleton& sk = p->source.reduced.skeleton;
  const engine::Skeleton& tk = p->target.reduced.skeleton;
  if (args.json) {
    Json j;
    j["source"] = side_json(p->source, p->foot_roles, p->source_level_slots);
    j["target"] = side_json(p->target, p->foot_roles, p->target_level_slots);
    j["end_effectors"] = Json::array();
    for (size_t i = 0; i < p->ee_roles.size(); ++i)
      j["end_effectors"].push_back({{"role", role_name(p->ee_roles[i])},
                                    {"source", sk.name(p->source.end_effectors[i])},
                                    {"target", tk.name(p->target.end_effectors[i])}});
    std::vector<std::string> feet;
    for (Role r : p->foot_roles) feet.emplace_back(role_name(r));
    j["foot_roles"] = feet;
    j["final_slots"] = p->final_slots;
    print_json(j);
    return 0;
  }
  std::printf("%s", p->description.c_str());
  std::printf("end-effectors (role: source -> target)%s\n", p->foot_roles.size() == 4 ? ", four feet" : ", two feet");
  for (size_t i = 0; i < p->ee_roles.size(); ++i) {
    const bool foot = i < p->foot_roles.size();
    std::printf("  %-12s %s -> %s%s\n", role_name(p->ee_roles[i]), sk.name(p->source.end_effectors[i]).c_str(),
                tk.name(p->target.end_effectors[i]).c_str(), foot ? "  (foot)" : "");
  }
  std::printf("slots per pooling level: source %s, target %s\n", slot_line(p->source_level_slots).c_str(),
              slot_line(p->target_level_slots).c_str());
  return 0;
}

CommandRun declare_pair(CLI::App& cli) {
  auto a = std::make_shared<PairArgs>();
  cli.add_option("--source", a->sources, "source clips (BVH, glTF/GLB), all of one skeleton")->type_name("CLIP")->required();
  cli.add_option("--target", a->targets, "target pose files: every BVH frame and glTF keyframe is a pose")
      ->type_name("POSES")->required();
  cli.add_flag("--json", a->json, "machine-readable output");
  declare_pairing_options(cli, &a->pairing);
  return [a] { return run_pair(*a); };
}

const CommandRegistrar kRegister{Command{
    "pair",
    "show how a source and a target pair (roles, dropped joints, end-effectors, slots) without training",
    "p2m pair --source CLIP... --target POSES... [--json] [--source-drop J...] [--target-drop J...] "
    "[--source-ee ROLE=J] [--target-ee ROLE=J]",
    "", declare_pair}};

}  // namespace
}  // namespace p2m::app
