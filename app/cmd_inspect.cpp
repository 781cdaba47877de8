// `p2m inspect`: what a file holds, as text for people or JSON for programs.
#include <cstdio>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

#include "app/cli_json.h"
#include "app/cli_values.h"
#include "app/command.h"
#include "engine/analysis.h"
#include "engine/clip_io.h"
#include "engine/kinematics.h"

namespace p2m::app {
namespace {

using namespace p2m::engine;

// The file's own joints (End Sites excluded) and a map from skeleton index to that list.
struct JointLists {
  std::vector<int> joints, end_sites;
  std::vector<int> listed_index;  // skeleton index -> index in `joints`, or -1
};

JointLists split_joints(const Skeleton& sk) {
  JointLists l;
  l.listed_index.assign(sk.joint_count(), -1);
  for (int j = 0; j < sk.joint_count(); ++j) {
    if (sk.is_end_site(j)) {
      l.end_sites.push_back(j);
    } else {
      l.listed_index[j] = static_cast<int>(l.joints.size());
      l.joints.push_back(j);
    }
  }
  return l;
}

std::vector<std::string> names_of(const Skeleton& sk, const std::vector<int>& idx) {
  std::vector<std::string> out;
  for (int j : idx) out.push_back(sk.name(j));
  return out;
}

void print_tree(const Skeleton& sk, int j, int depth) {
  std::printf("  %*s%s%s\n", depth * 2, "", sk.name(j).c_str(), sk.is_end_site(j) ? " (end site)" : "");
  for (int c : sk.children(j)) print_tree(sk, c, depth + 1);
}

Json vec_json(Vec3 v) { return Json::array({v.x, v.y, v.z}); }

struct InspectArgs {
  std::string path;
  LoadOptions load;
  bool json = false;
  std::optional<int> positions;  // a frame
};

int run_inspect(const InspectArgs& args) {
  const std::string& path = args.path;
  const LoadOptions& lo = args.load;

  // One read: every clip of the file (all glTF animations plus the rest pose), then the chosen one.
  auto loaded = load_pose_sources(path, lo);
  if (!loaded) return report_error(loaded.message());
  const std::vector<Clip> clips = std::move(*loaded);
  auto chosen = find_clip(clips, path, lo.gltf_animation);
  if (!chosen) return report_error(chosen.message());
  const Clip& clip = clips[*chosen];
  const Skeleton& sk = clip.skeleton;
  const Motion& m = clip.motion;

  const int pos_frame = args.positions.value_or(-1);
  if (pos_frame >= m.frame_count())
    return report_error(format_error(path, 0, "--positions frame out of range",
                                     "a frame in [0, " + std::to_string(m.frame_count() - 1) + "]", std::to_string(pos_frame)));

  const SkeletonAnalysis a = analyze_clip(clip);
  const JointLists lists = split_joints(sk);
  std::vector<int> parents;
  for (int j : lists.joints) parents.push_back(sk.parent(j) < 0 ? -1 : lists.listed_index[sk.parent(j)]);

  if (args.json) {
    Json j;
    j["file"] = path;
    j["clip"] = clip.name;
    j["joints"] = lists.joints.size();
    j["end_site_count"] = lists.end_sites.size();
    j["frames"] = m.frame_count();
    j["frame_time"] = m.frame_time_s();
    j["fps"] = m.fps();
    j["duration_s"] = m.frame_time_s() * m.frame_count();
    j["root"] = sk.name(0);
    j["joint_names"] = names_of(sk, lists.joints);
    j["parents"] = parents;
    j["end_sites"] = Json::array();
    for (int e : lists.end_sites) j["end_sites"].push_back({{"name", sk.name(e)}, {"parent", sk.name(sk.parent(e))}});
    j["end_effectors"] = names_of(sk, a.end_effectors);
    j["feet"] = names_of(sk, a.feet);
    j["height"] = a.height;
    j["up_axis"] = a.up == UpAxis::Y ? "Y" : "Z";
    j["units_guess"] = a.units_guess;
    j["metres_per_unit"] = a.metres_per_unit;
    j["chains"] = Json::array();
    for (const auto& c : a.chains)
      j["chains"].push_back({{"from", sk.name(c.start)}, {"joints", names_of(sk, c.joints)}, {"ends_at_leaf", c.ends_at_leaf}});
    if (clips.size() > 1 || clip.name != clips.front().name) {
      j["animations"] = Json::array();
      for (const Clip& c : clips) j["animations"].push_back({{"name", c.name}, {"frames", c.motion.frame_count()}});
    }
    if (pos_frame >= 0) {
      const WorldPose p = world_pose(sk, m, pos_frame);
      Json joints = Json::array(), end_sites = Json::array();
      for (int jt : lists.joints) joints.push_back(vec_json(p.positions[jt]));
      for (int e : lists.end_sites) end_sites.push_back(vec_json(p.positions[e]));
      j["positions"] = {{"frame", pos_frame}, {"joints", joints}, {"end_sites", end_sites}};
    }
    print_json(j);
    return 0;
  }

  std::printf("%s%s\n", path.c_str(), clip.name.empty() ? "" : ("  [" + clip.name + "]").c_str());
  std::printf("  joints      %zu (+%zu end sites), root '%s'\n", lists.joints.size(), lists.end_sites.size(), sk.name(0).c_str());
  std::printf("  frames      %d at %.6g s (%.3g fps), %.2f s\n", m.frame_count(), m.frame_time_s(), m.fps(),
              m.frame_time_s() * m.frame_count());
  std::printf("  units       %s (guess; 1 unit = %g m), up axis %s\n", a.units_guess.c_str(), a.metres_per_unit,
              a.up == UpAxis::Y ? "Y" : "Z");
  std::printf("  height H    %.6g (foot chain + head chain)\n", a.height);
  std::printf("  feet        ");
  for (int f : a.feet) std::printf("%s ", sk.name(f).c_str());
  std::printf("\n  end-effectors ");
  for (int e : a.end_effectors) std::printf("%s ", sk.name(e).c_str());
  std::printf("\n  chains      %zu\n", a.chains.size());
  for (const auto& c : a.chains) {
    std::printf("    from %-18s", sk.name(c.start).c_str());
    for (int jt : c.joints) std::printf(" %s", sk.name(jt).c_str());
    std::printf("\n");
  }
  if (clips.size() > 1) {
    std::printf("  animations\n");
    for (const Clip& c : clips) std::printf("    %-20s %d frames\n", c.name.c_str(), c.motion.frame_count());
  }
  std::printf("  hierarchy\n");
  print_tree(sk, 0, 1);
  if (pos_frame >= 0) {
    const WorldPose p = world_pose(sk, m, pos_frame);
    std::printf("  world positions at frame %d\n", pos_frame);
    for (int jt = 0; jt < sk.joint_count(); ++jt)
      std::printf("    %-24s %12.6f %12.6f %12.6f\n", sk.name(jt).c_str(), p.positions[jt].x, p.positions[jt].y, p.positions[jt].z);
  }
  return 0;
}

CommandRun declare_inspect(CLI::App& cli) {
  auto a = std::make_shared<InspectArgs>();
  cli.add_option("FILE", a->path, "a clip or pose file (.bvh, .gltf, .glb)")->required();
  cli.add_flag("--json", a->json, "machine-readable output");
  cli.add_option("--positions", a->positions, "also print the world position of every joint at FRAME")
      ->type_name("FRAME")->check(integer_in(0, 1 << 30));
  cli.add_option("--animation", a->load.gltf_animation, "glTF: which animation (default: the first)")->type_name("NAME");
  cli.add_option("--fps", a->load.gltf_sample_fps, "glTF: resampling rate (default 30)")->type_name("RATE")->check(number_in(1, 1000));
  return [a] { return run_inspect(*a); };
}

const CommandRegistrar kRegistrar(Command{
    "inspect", "show joints, hierarchy, frames, units, chains, end-effectors, feet and height of a file",
    "p2m inspect FILE [--json] [--positions FRAME] [--animation NAME] [--fps RATE]", "", declare_inspect});

}  // namespace
}  // namespace p2m::app
