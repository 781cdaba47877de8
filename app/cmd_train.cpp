// `p2m train`: trains the asymmetric CycleGAN on source clips and target poses and writes a .p2m model,
// with a live progress line on a terminal and plain periodic lines when piped.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>

#include <CLI/CLI.hpp>

#include "app/cli_pairing_options.h"
#include "app/cli_values.h"
#include "app/command.h"
#include "engine/clip_io.h"
#include "retarget/trainer.h"

namespace p2m::app {
namespace {

using namespace p2m::retarget;

// The default budget (batch 16): 6 MANN dog clips -> Fox took 369 s, -> elephant 323 s with --threads 2 on
// the 2-core machine (tests/eval/run_acceptance.sh); the frame-level and no-GAN runs are faster. The
// issue's limit is 15 minutes, so a longer default is possible; it has not been evaluated yet.
constexpr int kDefaultSteps = 1200;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string format_eta(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const int t = static_cast<int>(s + 0.5);
  char b[32];
  if (t >= 3600) std::snprintf(b, sizeof b, "%d:%02d:%02d", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(b, sizeof b, "%d:%02d", t / 60, t % 60);
  return b;
}

// `step N/T  G x (advP .. cyc ..)  D_P x D_M x  R steps/s  ETA m:ss`: the terms of kLossTerms that
// have a progress tag, in its order, those before the generator total inside its parentheses.
std::string progress_line(const Trainer& t, int total, double steps_per_s) {
  const IterationLosses& l = t.last_losses().losses;
  auto term = [&](const LossTerm& k) {
    char b[48];
    std::snprintf(b, sizeof b, "%s %.*f", k.progress, k.digits, l.*k.field);
    return std::string(b);
  };
  std::string generator_terms, line = "step " + std::to_string(t.step_count()) + "/" + std::to_string(total) + "  ";
  bool after_total = false;
  for (const LossTerm& k : kLossTerms) {
    if (!k.progress) continue;
    if (k.field == &IterationLosses::generator_total) {
      line += term(k) + " (" + generator_terms + ") ";
      after_total = true;
    } else if (!after_total) {
      generator_terms += (generator_terms.empty() ? "" : " ") + term(k);
    } else {
      line += " " + term(k);
    }
  }
  char b[96];
  std::snprintf(b, sizeof b, "  %.2f steps/s  ETA %s", steps_per_s,
                format_eta(steps_per_s > 0 ? (total - t.step_count()) / steps_per_s : -1).c_str());
  return line + b;
}

// NAME=VALUE with NAME a row of kLossWeightNames and VALUE a finite number >= 0.
std::optional<std::pair<float LossWeights::*, float>> parse_loss_weight(const std::string& v) {
  const size_t eq = v.find('=');
  if (eq == std::string::npos) return std::nullopt;
  const std::string name = v.substr(0, eq), value = v.substr(eq + 1);
  const auto row = std::find_if(std::begin(kLossWeightNames), std::end(kLossWeightNames),
                                [&](const LossWeightName& n) { return name == n.name; });
  char* end = nullptr;
  const float w = value.empty() ? -1.0f : std::strtof(value.c_str(), &end);
  if (row == std::end(kLossWeightNames) || end != value.c_str() + value.size() || !std::isfinite(w) || w < 0)
    return std::nullopt;
  return std::pair{row->field, w};
}

std::string loss_weight_names() {
  std::vector<std::string> names;
  for (const LossWeightName& n : kLossWeightNames) names.push_back(n.name);
  return list_choices(names);
}

struct TrainArgs {
  std::vector<std::string> sources, targets, ablations, loss_weights;
  std::string out, preview;
  std::string variant = variant_name(Variant::kP2m), root_height = "grounded", precision = "auto";
  double learning_rate = TrainConfig{}.learning_rate;
  std::string learning_rate_schedule = learning_rate_schedule_name(TrainConfig{}.learning_rate_schedule);
  int steps = kDefaultSteps, seed = 1, threads = 0, checkpoint_every = 0, progress_every = 50;
  int batch = TrainConfig{}.batch_size, window = TrainConfig{}.window;
  double fps = TrainConfig{}.fps;
  bool resume = false;
  PairingArgs pairing;
};

std::string shortest(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

int run_train(const TrainArgs& args) {
  const std::vector<std::string>& sources = args.sources;
  const std::vector<std::string>& targets = args.targets;
  const std::string& out = args.out;

  TrainerInputs in;
  Variant chosen{};
  variant_from_name(args.variant, &chosen);  // one of the names: checked when parsed
  in.model = ModelConfig::for_variant(chosen);
  in.model.grounded_root = args.root_height == "grounded";
  in.train.seed = static_cast<unsigned long long>(args.seed);
  in.train.threads = args.threads;
  in.train.batch_size = args.batch;
  in.train.window = args.window;
  in.train.fps = static_cast<float>(args.fps);
  in.train.learning_rate = static_cast<float>(args.learning_rate);
  learning_rate_schedule_from_name(args.learning_rate_schedule, &in.train.learning_rate_schedule);  // checked when parsed
  in.train.schedule_steps = args.steps;
  in.pairing = pairing_options(args.pairing);
  nn::parse_precision(args.precision, &in.precision);  // one of the names: checked when parsed
  // Ablations of docs/method.md §9 on the full method: a term's weight set to 0, or G not trained against D_M.
  for (const std::string& a : args.ablations) {
    if (a == "contact") in.train.weights.contact = 0;
    else if (a == "ee") in.train.weights.ee_offset = in.train.weights.ee_velocity = 0;
    else if (a == "dm-to-g") in.train.motion_adversarial_for_g = false;
    else if (a == "root") in.train.weights.root = 0;
  }
  for (const std::string& w : args.loss_weights) {
    const auto [field, value] = *parse_loss_weight(w);  // validated when parsed
    in.train.weights.*field = value;
  }
  const int steps = args.steps;
  const int every = args.checkpoint_every > 0 ? args.checkpoint_every : std::max(100, steps / 10);
  const std::string& preview = args.preview;
  const std::string& variant = args.variant;

  for (const std::string& p : sources) {
    auto c = engine::load_clip(p);
    if (!c) return report_error(c.message());
    in.source_clips.push_back(std::move(*c));
  }
  for (const std::string& p : targets) {
    auto c = engine::load_pose_sources(p);
    if (!c) return report_error(c.message());
    for (engine::Clip& clip : *c) in.target_poses.push_back(std::move(clip));
  }

  const bool resume = args.resume;
  if (resume && !std::filesystem::exists(out))
    return report_error(format_error(out, 0, "--resume: no model file to continue", "an existing MODEL.p2m", "no file"));
  Result<std::unique_ptr<Trainer>> made = resume ? Trainer::resume(out, std::move(in)) : Trainer::create(std::move(in));
  if (!made) return report_error(made.message());
  Trainer& t = **made;
  const bool tty = isatty(fileno(stdout)) != 0;
  std::printf("%s", t.pairing().description.c_str());
  std::printf("training %s for %d steps (from step %d), batch %d, %d fps, %s products\n", variant.c_str(), steps,
              t.step_count(), t.train_config().batch_size, static_cast<int>(t.train_config().fps),
              nn::precision_name(t.precision()));
  std::fflush(stdout);

  const double t0 = now_s();
  const int first = t.step_count();
  bool saved_once = false;
  while (t.step_count() < steps) {
    if (auto s = t.step(); !s) {
      if (tty) std::printf("\n");
      return report_error(s.message() + (saved_once || resume ? "; the last good checkpoint is kept in " + out
                                                                            : "; no model file was written"));
    }
    const double rate = (t.step_count() - first) / std::max(1e-9, now_s() - t0);
    if (tty) {
      std::printf("\r%s\x1b[K", progress_line(t, steps, rate).c_str());
      std::fflush(stdout);
    } else if (t.step_count() % args.progress_every == 0 || t.step_count() == steps) {
      std::printf("%s\n", progress_line(t, steps, rate).c_str());
      std::fflush(stdout);
    }
    if (t.step_count() % every == 0 && t.step_count() < steps) {
      if (auto s = t.save(out); !s) return report_error(s.message());
      saved_once = true;
    }
  }
  if (tty) std::printf("\n");
  if (auto s = t.save(out); !s) return report_error(s.message());
  std::printf("wrote %s (step %d, %.1f s)\n", out.c_str(), t.step_count(), now_s() - t0);
  if (!preview.empty() && !t.source_clips().empty()) {
    auto clip = t.retarget(t.source_clips().front());
    if (!clip) return report_error(clip.message());
    if (auto s = engine::save_clip(preview, *clip); !s) return report_error(s.message());
    std::printf("wrote %s (preview of %s)\n", preview.c_str(), t.source_clips().front().source.c_str());
  }
  return 0;
}

CommandRun declare_train(CLI::App& cli) {
  auto a = std::make_shared<TrainArgs>();
  std::vector<std::string> variants;
  for (const VariantName& v : kVariantNames) variants.push_back(v.name);
  cli.add_option("--source", a->sources, "source clips (BVH, glTF/GLB)")->type_name("CLIP")->required();
  cli.add_option("--target", a->targets, "target pose files: every BVH frame and glTF keyframe is a pose")
      ->type_name("POSES")->required();
  cli.add_option("--out", a->out, "the model file to write (.p2m)")->type_name("MODEL.p2m")->required();
  cli.add_option("--steps", a->steps, "total training steps (default " + std::to_string(kDefaultSteps) + ")")
      ->type_name("N")->check(integer_in(1, 100000000));
  cli.add_option("--seed", a->seed, "random seed (default 1)")->type_name("S")->check(integer_in(0, 2147483647));
  cli.add_option("--threads", a->threads, "compute threads (default: all cores)")->type_name("K")->check(integer_in(0, 64));
  cli.add_option("--variant", a->variant, variant_choices() + " (default " + variant_name(Variant::kP2m) + ")")
      ->type_name("V")->check(one_of(variants, "unknown variant"));
  cli.add_option("--root-height", a->root_height,
                 "grounded (default: the root's height above the ground) or integrated (the original method's "
                 "integrated vertical velocity)")
      ->type_name("MODE")->check(one_of({"grounded", "integrated"}, "unknown root height"));
  cli.add_option("--precision", a->precision,
                 "the convolutions' and critics' products: auto (default: bf16 where the CPU has avx512_bf16, else "
                 "fp32), fp32 or bf16 (fp32 accumulation and fp32 weights either way)")
      ->type_name("P")->check(one_of({"auto", "fp32", "bf16"}, "unknown precision"));
  cli.add_option("--learning-rate", a->learning_rate,
                 "the optimisers' learning rate at the first step (default " + shortest(TrainConfig{}.learning_rate) + ")")
      ->type_name("LR")->check(number_in(1e-8, 1.0));
  cli.add_option("--learning-rate-schedule", a->learning_rate_schedule,
                 "constant, or linear: falling to zero at --steps (default " + a->learning_rate_schedule +
                     "; --resume to a larger --steps stretches the fall to it)")
      ->type_name("S")->check(one_of({std::begin(kLearningRateScheduleNames), std::end(kLearningRateScheduleNames)},
                                     "unknown learning rate schedule"));
  cli.add_flag("--resume", a->resume, "continue the run saved in --out");
  cli.add_option("--ablate", a->ablations,
                 "contact (no contact loss), ee (no end-effector losses), dm-to-g (G gets no gradient from D_M) or "
                 "root (no root loss); repeatable")
      ->type_name("TERM")->allow_extra_args(false)->check(one_of({"contact", "ee", "dm-to-g", "root"}, "unknown ablation"));
  cli.add_option("--loss-weight", a->loss_weights,
                 "a loss term's weight instead of its default (docs/method.md section 5), after any --ablate (--resume keeps the file's); NAME is " +
                     loss_weight_names() + "; repeatable")
      ->type_name("NAME=W")->allow_extra_args(false)
      ->check(valid_if([](const std::string& v) { return parse_loss_weight(v).has_value(); },
                       "NAME=W with NAME one of " + loss_weight_names() + " and W a number >= 0"));
  cli.add_option("--batch", a->batch, "windows per step (default 16)")->type_name("N")->check(integer_in(1, 4096));
  cli.add_option("--fps", a->fps, "the source is resampled to this rate (default 30)")->type_name("RATE")->check(number_in(1, 1000));
  cli.add_option("--window", a->window, "frames per training window, a multiple of 4 (default 64)")
      ->type_name("T")->check(integer_in(16, 1024));
  cli.add_option("--checkpoint-every", a->checkpoint_every, "steps between checkpoints into --out (default steps/10)")
      ->type_name("N")->check(integer_in(0, 100000000));
  cli.add_option("--progress-every", a->progress_every, "steps between progress lines when not on a terminal (default 50)")
      ->type_name("N")->check(integer_in(1, 100000000));
  cli.add_option("--preview", a->preview, "also write a retarget of the first source clip to this BVH")->type_name("BVH");
  declare_pairing_options(cli, &a->pairing);
  return [a] { return run_train(*a); };
}

const CommandRegistrar kRegister{Command{
    "train",
    "train a retargeting model from source clips and target poses",
    "p2m train --source CLIP... --target POSES... --out MODEL.p2m [--steps N] [--seed S] [--threads K] "
    "[--variant " + variant_choices("|", "|") + "] [--precision auto|fp32|bf16] [--learning-rate LR] "
    "[--learning-rate-schedule constant|linear] [--ablate contact|ee|dm-to-g|root]... "
    "[--loss-weight NAME=W]... [--resume]",
    "", declare_train}};

}  // namespace
}  // namespace p2m::app
