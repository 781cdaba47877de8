// `p2m convert`: BVH -> BVH (faithful round trip) and glTF/GLB -> BVH.
#include "app/command.h"
#include "engine/clip_io.h"

namespace p2m::app {
namespace {

using namespace p2m::engine;

int run_convert(const Args& args) {
  if (args.positional.size() != 2)
    return report_error("convert: expected IN and OUT, found " + std::to_string(args.positional.size()) +
                        " arguments (see `p2m convert --help`)");
  LoadOptions lo;
  if (auto s = parse_double_option(args, "--fps", 1, 1000, &lo.gltf_sample_fps); !s) return report_error(s.message());
  lo.gltf_animation = args.get("--animation");
  auto clip = load_clip(args.positional[0], lo);
  if (!clip) return report_error(clip.message());
  if (auto s = save_clip(args.positional[1], *clip); !s) return report_error(s.message());
  return 0;
}

const CommandRegistrar kRegistrar(Command{
    "convert", "convert a clip: BVH -> BVH, glTF/GLB -> BVH",
    "p2m convert IN OUT.bvh [--animation NAME] [--fps RATE]",
    {{"--animation", true, false, false, "glTF: which animation (default: the first; the rest pose if none)"},
     {"--fps", true, false, false, "glTF: resampling rate (default 30)"}},
    run_convert});

}  // namespace
}  // namespace p2m::app
