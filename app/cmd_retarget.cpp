// `p2m retarget`: runs a trained model's generator over a whole source clip (any length) and writes the
// result on the target's own skeleton.
#include <cstdio>

#include "app/command.h"
#include "engine/clip_io.h"
#include "app/args.h"
#include "retarget/model.h"

namespace p2m::app {
namespace {

using namespace p2m::retarget;

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

int run_retarget(const Args& args) {
  if (!args.positional.empty())
    return report_error("retarget: unexpected argument '" + args.positional.front() + "' (see `p2m retarget --help`)");
  const std::string model_path = args.get("--model"), input = args.get("--input"), out = args.get("--out");
  if (model_path.empty() || input.empty() || out.empty())
    return report_error("retarget: --model MODEL.p2m, --input CLIP and --out OUT.bvh are required");
  if (!ends_with(out, ".bvh") && !ends_with(out, ".BVH"))
    return report_error(format_error(out, 0, "unsupported output format", "a .bvh file", "'" + out + "'"));
  RetargetOptions options;
  if (auto s = parse_on_off_option(args, "--cleanup", &options.cleanup); !s) return report_error(s.message());
  auto model = Model::load(model_path);
  if (!model) return report_error(model.message());
  auto clip = engine::load_clip(input);
  if (!clip) return report_error(clip.message());
  auto result = model->retarget(*clip, options);
  if (!result) return report_error(result.message());
  if (auto s = engine::save_clip(out, *result); !s) return report_error(s.message());
  std::printf("wrote %s: %d frames at %g fps on %s (%d joints)\n", out.c_str(), result->motion.frame_count(),
              result->motion.fps(), model->pairing().target.source.c_str(), result->skeleton.joint_count());
  return 0;
}

const CommandRegistrar kRegister{Command{
    "retarget",
    "retarget a source clip with a trained model",
    "p2m retarget --model MODEL.p2m --input CLIP --out OUT.bvh [--cleanup on|off]",
    {
        {"--model", true, false, false, "a model written by p2m train"},
        {"--input", true, false, false, "a clip of the model's source skeleton (BVH, glTF/GLB)"},
        {"--out", true, false, false, "the retargeted clip (BVH) on the target's skeleton"},
        {"--cleanup", true, false, false, "on (default: grounding and foot lock) or off (the raw network output)"},
    },
    run_retarget}};

}  // namespace
}  // namespace p2m::app
