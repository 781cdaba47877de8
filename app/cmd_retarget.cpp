// `p2m retarget`: runs a trained model's generator over whole source clips (any length) and writes
// each result on the target's own skeleton: BVH, or glTF/GLB (the target's own asset with the clip
// added, or a generated proxy character for a BVH target). One clip (--out) or a batch (--out-dir):
// the model is loaded once, every clip is tried, and a bad clip costs only its own output.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include <CLI/CLI.hpp>

#include "app/cli_retarget_options.h"
#include "app/cli_values.h"
#include "app/command.h"
#include "engine/clip_io.h"
#include "retarget/model.h"

namespace p2m::app {
namespace {

using namespace p2m::retarget;
namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}
bool is_gltf(const std::string& path) { return lower_extension(path) == ".glb" || lower_extension(path) == ".gltf"; }
bool is_output_type(const std::string& path) { return lower_extension(path) == ".bvh" || is_gltf(path); }

// The glTF the model's target skeleton came from: --target-asset, else the target file the model
// stores (as given to `p2m train`, tried from here and from the model's folder). Empty: a BVH target.
Result<std::string> find_target_asset(const std::string& target_asset, const Model& model, const std::string& model_path) {
  if (!target_asset.empty()) {
    const std::string& a = target_asset;
    if (!is_gltf(a)) return Status::error(format_error(a, 0, "--target-asset is not a glTF file", "a .glb or .gltf file"));
    if (!fs::is_regular_file(a)) return Status::error(format_error(a, 0, "--target-asset: cannot open file", "an existing file"));
    return a;
  }
  const std::string stored = model.pairing().target.source;
  if (!is_gltf(stored)) return std::string();
  for (const fs::path& p : {fs::path(stored), fs::path(model_path).parent_path() / stored})
    if (fs::is_regular_file(p)) return p.string();
  return Status::error(format_error(model_path, 0, "the model's target asset '" + stored + "' is missing",
                                    "the glTF the model was trained on (or pass --target-asset PATH)"));
}

// One clip: load, retarget, write (atomically). The retarget itself is the one line in the middle.
Result<engine::Clip> retarget_one(const Model& model, const std::string& input, const std::string& out,
                                  const engine::SaveOptions& save, const RetargetOptions& options) {
  auto clip = engine::load_clip(input);
  if (!clip) return clip.status();
  auto result = model.retarget(*clip, options);
  if (!result) return result.status();
  result->name = clip->name;  // the exported animation carries the source clip's name
  if (auto s = engine::save_clip(out, *result, save); !s) return s;
  return result;
}

// Progress of a batch: a redrawn bar on a terminal, one plain line per clip otherwise.
class Progress {
 public:
  explicit Progress(size_t total) : total_(total), tty_(isatty(fileno(stderr)) != 0) {}
  void done(size_t k, const std::string& what) {
    if (tty_) {
      const int width = 30, filled = int(width * k / total_);
      std::fprintf(stderr, "\r[%s%s] %zu/%zu %s\x1b[K", std::string(size_t(filled), '#').c_str(),
                   std::string(size_t(width - filled), ' ').c_str(), k, total_, what.c_str());
      if (k == total_) std::fputc('\n', stderr);
    } else {
      std::printf("retarget %zu/%zu: %s\n", k, total_, what.c_str());
      std::fflush(stdout);
    }
  }
  // An error line must not land in the middle of the bar.
  void error(const std::string& message) {
    if (tty_) std::fputs("\r\x1b[K", stderr);
    report_error(message);
  }

 private:
  size_t total_;
  bool tty_;
};

struct RetargetArgs {
  std::string model, out, out_dir, format = "bvh", target_asset;
  std::vector<std::string> inputs;
  engine::SaveOptions save;
  std::string root_motion = "keep";
  RetargetChoices retargeting;
};

int run_retarget(const RetargetArgs& args) {
  const std::string &model_path = args.model, &out = args.out, &out_dir = args.out_dir, &format = args.format;
  const std::vector<std::string>& inputs = args.inputs;
  if (model_path.empty() || inputs.empty() || out.empty() == out_dir.empty())
    return report_error("retarget: --model MODEL.p2m, --input CLIP... and one of --out OUT or --out-dir DIR are required");
  if (!out.empty() && inputs.size() != 1)
    return report_error("retarget: --out takes one --input; found " + std::to_string(inputs.size()) + " (use --out-dir DIR)");
  if (!out.empty() && !is_output_type(out))
    return report_error(format_error(out, 0, "unsupported output format", "a .bvh, .glb or .gltf file", "'" + out + "'"));
  engine::SaveOptions save = args.save;
  engine::root_motion_from_name(args.root_motion, &save.root_motion);  // one of its names: checked when parsed

  // Every output path is known (and distinct) before any work is done.
  std::vector<std::string> outputs;
  if (!out.empty()) {
    outputs.push_back(out);
  } else {
    if (!fs::is_directory(out_dir))
      return report_error(format_error(out_dir, 0, "--out-dir is not a folder", "an existing folder"));
    std::set<std::string> seen;
    for (const std::string& in : inputs) {
      outputs.push_back((fs::path(out_dir) / fs::path(in).stem()).string() + "." + format);
      if (!seen.insert(outputs.back()).second)
        return report_error(format_error(in, 0, "two inputs would write the same output", "distinct file names", outputs.back()));
    }
  }
  const RetargetOptions options = retarget_options(args.retargeting);
  auto model = Model::load(model_path);
  if (!model) return report_error(model.message());
  bool wants_gltf = false;
  for (const std::string& o : outputs) wants_gltf = wants_gltf || is_gltf(o);
  if (wants_gltf) {
    auto asset = find_target_asset(args.target_asset, *model, model_path);
    if (!asset) return report_error(asset.message());
    save.target_asset = *asset;
  }

  if (!out.empty()) {
    auto result = retarget_one(*model, inputs[0], out, save, options);
    if (!result) return report_error(result.message());
    std::printf("wrote %s: %d frames at %g fps on %s (%d joints)\n", out.c_str(), result->motion.frame_count(),
                result->motion.fps(), model->pairing().target.source.c_str(), result->skeleton.joint_count());
    return 0;
  }
  Progress progress(inputs.size());
  size_t failed = 0;
  long frames = 0;
  const auto start = std::chrono::steady_clock::now();
  for (size_t k = 0; k < inputs.size(); ++k) {
    auto result = retarget_one(*model, inputs[k], outputs[k], save, options);
    if (result) frames += result->motion.frame_count();
    else ++failed, progress.error(result.message());
    progress.done(k + 1, fs::path(inputs[k]).filename().string() + (result ? " -> " + outputs[k] : " failed"));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("retargeted %zu of %zu clips (%ld frames) in %.2f s: %.2f clips/s\n", inputs.size() - failed, inputs.size(),
              frames, s, double(inputs.size()) / s);
  return failed ? 1 : 0;
}

CommandRun declare_retarget(CLI::App& cli) {
  auto a = std::make_shared<RetargetArgs>();
  cli.add_option("--model", a->model, "a model written by p2m train")->type_name("MODEL.p2m");
  cli.add_option("--input", a->inputs, "clips of the model's source skeleton (BVH, glTF/GLB)")->type_name("CLIP");
  cli.add_option("--out", a->out, "the retargeted clip on the target's skeleton (BVH, GLB or glTF)")->type_name("OUT");
  cli.add_option("--out-dir", a->out_dir, "batch: one output per input, named after it")->type_name("DIR");
  cli.add_option("--format", a->format, "batch output format: bvh (default), glb or gltf")
      ->type_name("FORMAT")->check(one_of({"bvh", "glb", "gltf"}));
  cli.add_option("--target-asset", a->target_asset, "glTF output: the target's glTF/GLB (default: the file the model was trained on)")
      ->type_name("GLB");
  cli.add_flag("--replace-animations", a->save.replace_animations, "glTF output: drop the target asset's own animations");
  cli.add_option("--root-motion", a->root_motion, "keep (default) or in-place: remove the root's travel on the ground")
      ->type_name("MODE")->check(one_of({"keep", "in-place"}));
  declare_retarget_options(cli, &a->retargeting, "grounding and foot lock");
  return [a] { return run_retarget(*a); };
}

const CommandRegistrar kRegister{Command{
    "retarget",
    "retarget source clips with a trained model",
    "p2m retarget --model MODEL.p2m --input CLIP --out OUT.bvh|.glb|.gltf\n"
    "       p2m retarget --model MODEL.p2m --input CLIP... --out-dir DIR [--format bvh|glb|gltf] [--cleanup on|off] [--root source|network]",
    "", declare_retarget}};

}  // namespace
}  // namespace p2m::app
