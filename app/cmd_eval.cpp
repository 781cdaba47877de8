// `p2m eval`: the ground-truth-free metrics of docs/method.md §8 for a model on source clips, per clip and
// averaged, as a table or JSON.
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "app/cli_json.h"
#include "app/cli_retarget_options.h"
#include "app/cli_values.h"
#include "app/command.h"
#include "engine/clip_io.h"
#include "retarget/evaluation.h"

namespace p2m::app {
namespace {

using namespace p2m::retarget;

Json metrics_json(const ClipMetrics& m) {
  Json j;
  j["clip"] = m.name;
  j["frames"] = m.frames;
  j["jitter"] = m.jitter;
  j["source_jitter"] = m.source_jitter;
  j["jitter_root"] = m.jitter_root;
  j["jitter_root_relative"] = m.jitter_root_relative;
  j["contact_consistency"] = m.contact_consistency;
  j["foot_slide"] = m.foot_slide;
  j["source_foot_slide"] = m.source_foot_slide;
  j["contact_height"] = m.contact_height;
  j["penetration"] = m.penetration;
  j["body_penetration"] = m.body_penetration;
  j["source_contact"] = m.source_contact;
  j["contact_entries"] = m.contact_entries;
  j["precision"] = m.precision;
  j["recall"] = m.recall;
  j["epsilons"] = m.epsilons;
  j["precision_curve"] = m.precision_curve;
  j["recall_curve"] = m.recall_curve;
  return j;
}

// The model file's loss history, one object per step (what the studio plots), for reports.
int print_history(const std::string& model_path, const Model& model) {
  Json j;
  j["model"] = model_path;
  j["step"] = model.spec().step;
  j["history"] = Json::array();
  for (const LossRecord& r : model.spec().history) {
    Json record;
    record["step"] = r.step;
    for (const LossTerm& term : kLossTerms) record[term.name] = double(r.losses.*term.field);
    j["history"].push_back(std::move(record));
  }
  print_json(j);
  return 0;
}

struct EvalArgs {
  std::string model;
  std::vector<std::string> inputs;
  bool json = false, history = false;
  double epsilon = kDefaultPoseEpsilon;
  RetargetChoices retargeting;
};

int run_eval(const EvalArgs& args) {
  const std::string& model_path = args.model;
  const std::vector<std::string>& inputs = args.inputs;
  if (args.history) {
    if (model_path.empty()) return report_error("eval: --history needs --model MODEL.p2m");
    auto model = Model::load(model_path);
    if (!model) return report_error(model.message());
    return print_history(model_path, *model);
  }
  if (model_path.empty() || inputs.empty()) return report_error("eval: --model MODEL.p2m and --input CLIP... are required");
  const double epsilon = args.epsilon;
  const RetargetOptions options = retarget_options(args.retargeting);
  auto model = Model::load(model_path);
  if (!model) return report_error(model.message());
  const PoseSet poses = model_pose_set(*model);
  std::vector<ClipMetrics> all;
  for (const std::string& in : inputs) {
    auto clip = engine::load_clip(in);
    if (!clip) return report_error(clip.message());
    auto m = evaluate_clip(*model, *clip, poses, epsilon, options);
    if (!m) return report_error(m.message());
    all.push_back(std::move(*m));
  }
  const ClipMetrics mean = mean_metrics(all);
  if (args.json) {
    Json j;
    j["model"] = model_path;
    j["epsilon"] = epsilon;
    j["variant"] = variant_name(model->spec().model.variant);
    j["step"] = model->spec().step;
    j["cleanup"] = options.cleanup;
    j["root"] = args.retargeting.root;
    j["root_height"] = model->spec().model.grounded_root ? "grounded" : "integrated";
    j["clips"] = Json::array();
    for (const auto& m : all) j["clips"].push_back(metrics_json(m));
    j["mean"] = metrics_json(mean);
    // The contact metrics again, each clip weighted by its (frame, foot) contact entries.
    const ContactWeighted w = contact_weighted(all);
    j["contact_weighted"] = {{"contact_consistency", w.contact_consistency}, {"foot_slide", w.foot_slide},
                             {"source_foot_slide", w.source_foot_slide}, {"contact_height", w.contact_height}};
    // The averages also at the top level, so scripts read `jitter` etc. directly.
    for (const char* key : {"jitter", "contact_consistency", "foot_slide", "precision", "recall", "contact_height",
                            "penetration", "body_penetration", "source_contact"})
      j[key] = j["mean"][key];
    print_json(j);
    return 0;
  }
  std::printf("%-44s %7s %9s %8s %9s %8s %8s %9s %8s %9s %7s\n", "clip", "frames", "jitter", "contact", "foot_slide",
              "planted", "under", "any_under", "src_cont", "precision", "recall");
  auto row = [](const ClipMetrics& m) {
    std::printf("%-44s %7d %9.4f %7.1f%% %9.4f %8.3f %7.1f%% %8.1f%% %7.1f%% %8.1f%% %6.1f%%\n", m.name.c_str(), m.frames,
                m.jitter, 100 * m.contact_consistency, m.foot_slide, m.contact_height, 100 * m.penetration,
                100 * m.body_penetration, 100 * m.source_contact, 100 * m.precision, 100 * m.recall);
  };
  for (const auto& m : all) row(m);
  if (all.size() > 1) row(mean);
  std::printf("(jitter and foot_slide x100 in units of the target's height H; planted: mean |foot height| above the "
              "target's ground / H on the source's contact frames; under: frames with a foot > %g H below it; "
              "any_under: also any other joint but the toes (a tail, the hips) that far below the floor its own poses "
              "reach; "
              "precision/recall at epsilon %g H)\n",
              kPenetrationTolerance, epsilon);
  return 0;
}

CommandRun declare_eval(CLI::App& cli) {
  auto a = std::make_shared<EvalArgs>();
  cli.add_option("--model", a->model, "a model written by p2m train")->type_name("MODEL.p2m");
  cli.add_option("--input", a->inputs, "clips of the model's source skeleton")->type_name("CLIP");
  cli.add_flag("--json", a->json, "print JSON (keys jitter, contact_consistency, foot_slide, precision, recall)");
  cli.add_option("--epsilon", a->epsilon, "precision/recall threshold, mean joint distance / H (default 0.25)")
      ->type_name("E")->check(number_in(1e-6, 10));
  declare_retarget_options(cli, &a->retargeting, "grounding and foot lock, as retarget writes");
  cli.add_flag("--history", a->history, "print the model's loss history as JSON (one object per step) instead");
  return [a] { return run_eval(*a); };
}

const CommandRegistrar kRegister{Command{
    "eval",
    "metrics of a trained model on source clips (jitter, contacts, foot sliding, precision/recall)",
    "p2m eval --model MODEL.p2m --input CLIP... [--json] [--epsilon E] [--cleanup on|off] [--root source|network] | "
    "p2m eval --model MODEL.p2m --history",
    "", declare_eval}};

}  // namespace
}  // namespace p2m::app
