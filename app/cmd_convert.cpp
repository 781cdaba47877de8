// `p2m convert`: BVH -> BVH (faithful round trip), glTF/GLB -> BVH, and any clip -> glTF/GLB (a glTF
// input is written back as itself with the clip as an animation; a BVH gets a proxy character).
#include <memory>

#include <CLI/CLI.hpp>

#include "app/cli_values.h"
#include "app/command.h"
#include "engine/clip_io.h"

namespace p2m::app {
namespace {

using namespace p2m::engine;

struct ConvertArgs {
  std::string in, out;
  LoadOptions load;
  bool replace_animations = false;
  std::string root_motion = "keep";
};

bool is_gltf_input(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == "glb" || ext == "gltf";
}

int run_convert(const ConvertArgs& a) {
  SaveOptions so;
  so.replace_animations = a.replace_animations;
  root_motion_from_name(a.root_motion, &so.root_motion);  // one of its names: checked when parsed
  if (is_gltf_input(a.in)) so.target_asset = a.in;
  auto clip = load_clip(a.in, a.load);
  if (!clip) return report_error(clip.message());
  if (auto s = save_clip(a.out, *clip, so); !s) return report_error(s.message());
  return 0;
}

CommandRun declare_convert(CLI::App& cli) {
  auto a = std::make_shared<ConvertArgs>();
  cli.add_option("IN", a->in, "the clip to read (BVH, glTF, GLB)")->required();
  cli.add_option("OUT", a->out, "the file to write (.bvh, .glb or .gltf)")->required();
  cli.add_option("--animation", a->load.gltf_animation, "glTF: which animation (default: the first; the rest pose if none)")
      ->type_name("NAME");
  cli.add_option("--fps", a->load.gltf_sample_fps, "glTF: resampling rate (default 30)")->type_name("RATE")->check(number_in(1, 1000));
  cli.add_flag("--replace-animations", a->replace_animations, "glTF to glTF: keep only the converted animation");
  cli.add_option("--root-motion", a->root_motion, "keep (default) or in-place: remove the root's travel on the ground")
      ->type_name("MODE")->check(one_of({"keep", "in-place"}));
  return [a] { return run_convert(*a); };
}

const CommandRegistrar kRegistrar(Command{
    "convert", "convert a clip: BVH/glTF/GLB -> BVH, GLB or glTF",
    "p2m convert IN OUT.bvh|.glb|.gltf [--animation NAME] [--fps RATE] [--replace-animations] [--root-motion keep|in-place]",
    "", declare_convert});

}  // namespace
}  // namespace p2m::app
