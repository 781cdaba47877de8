// `p2m convert`: BVH -> BVH (faithful round trip), glTF/GLB -> BVH, and any clip -> glTF/GLB (a glTF
// input is written back as itself with the clip as an animation; a BVH gets a proxy character).
#include "app/command.h"
#include "engine/clip_io.h"

namespace p2m::app {
namespace {

using namespace p2m::engine;

bool is_gltf_input(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == "glb" || ext == "gltf";
}

int run_convert(const Args& args) {
  if (args.positional.size() != 2)
    return report_error("convert: expected IN and OUT, found " + std::to_string(args.positional.size()) +
                        " arguments (see `p2m convert --help`)");
  LoadOptions lo;
  if (auto s = parse_double_option(args, "--fps", 1, 1000, &lo.gltf_sample_fps); !s) return report_error(s.message());
  lo.gltf_animation = args.get("--animation");
  SaveOptions so;
  so.replace_animations = args.has("--replace-animations");
  if (!root_motion_from_name(args.get("--root-motion", "keep"), &so.root_motion))
    return report_error("convert: --root-motion: expected keep or in-place, found '" + args.get("--root-motion") + "'");
  if (is_gltf_input(args.positional[0])) so.target_asset = args.positional[0];
  auto clip = load_clip(args.positional[0], lo);
  if (!clip) return report_error(clip.message());
  if (auto s = save_clip(args.positional[1], *clip, so); !s) return report_error(s.message());
  return 0;
}

const CommandRegistrar kRegistrar(Command{
    "convert", "convert a clip: BVH/glTF/GLB -> BVH, GLB or glTF",
    "p2m convert IN OUT.bvh|.glb|.gltf [--animation NAME] [--fps RATE] [--replace-animations] [--root-motion keep|in-place]",
    {{"--animation", true, false, false, "glTF: which animation (default: the first; the rest pose if none)"},
     {"--fps", true, false, false, "glTF: resampling rate (default 30)"},
     {"--replace-animations", false, false, false, "glTF to glTF: keep only the converted animation"},
     {"--root-motion", true, false, false, "keep (default) or in-place: remove the root's travel on the ground"}},
    run_convert});

}  // namespace
}  // namespace p2m::app
