// `p2m train`: trains the asymmetric CycleGAN on source clips and target poses and writes a .p2m model,
// with a live progress line on a terminal and plain periodic lines when piped.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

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

Status parse_ee_map(const Args& a, const std::string& option, SideOptions* side) {
  for (const std::string& v : a.all(option)) {
    const size_t eq = v.find('=');
    Role role{};
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size() || !role_from_name(v.substr(0, eq), &role))
      return Status::error(format_error(option, 0, "expected ROLE=JOINT with ROLE one of head, front-left, front-right, "
                                        "hind-left, hind-right, tail", "ROLE=JOINT", "'" + v + "'"));
    side->ee_map.emplace_back(role, v.substr(eq + 1));
  }
  return Status::ok();
}

std::string format_eta(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const int t = static_cast<int>(s + 0.5);
  char b[32];
  if (t >= 3600) std::snprintf(b, sizeof b, "%d:%02d:%02d", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(b, sizeof b, "%d:%02d", t / 60, t % 60);
  return b;
}

std::string progress_line(const Trainer& t, int total, double steps_per_s) {
  const IterationLosses& l = t.last_losses().losses;
  char b[320];
  std::snprintf(b, sizeof b,
                "step %d/%d  G %.4f (cyc %.4f ae %.4f ee %.4f vel %.5f con %.4f advP %.3f advM %.3f)  "
                "D_P %.4f D_M %.4f  %.2f steps/s  ETA %s",
                t.step_count(), total, l.generator_total, l.cycle, l.auto_encoding, l.ee_offset, l.ee_velocity,
                l.contact, l.adversarial_pose, l.adversarial_motion, l.discriminator_pose_total,
                l.discriminator_motion_total, steps_per_s,
                format_eta(steps_per_s > 0 ? (total - t.step_count()) / steps_per_s : -1).c_str());
  return b;
}

int run_train(const Args& args) {
  if (!args.positional.empty())
    return report_error("train: unexpected argument '" + args.positional.front() + "' (see `p2m train --help`)");
  const std::vector<std::string>& sources = args.all("--source");
  const std::vector<std::string>& targets = args.all("--target");
  const std::string out = args.get("--out");
  if (sources.empty()) return report_error("train: --source CLIP... is required");
  if (targets.empty()) return report_error("train: --target POSES... is required");
  if (out.empty()) return report_error("train: --out MODEL.p2m is required");

  TrainerInputs in;
  const std::string variant = args.get("--variant", "p2m");
  if (variant == "p2m") in.model = ModelConfig::for_variant(Variant::kP2m);
  else if (variant == "frame-level") in.model = ModelConfig::for_variant(Variant::kFrameLevel);
  else if (variant == "no-gan") in.model = ModelConfig::for_variant(Variant::kNoGan);
  else return report_error(format_error("--variant", 0, "unknown variant", "p2m, frame-level or no-gan", "'" + variant + "'"));
  const std::string root_height = args.get("--root-height", "grounded");
  if (root_height == "integrated") in.model.grounded_root = false;
  else if (root_height != "grounded")
    return report_error(format_error("--root-height", 0, "unknown root height", "grounded or integrated", "'" + root_height + "'"));
  int steps = kDefaultSteps, seed = 1, threads = 0, batch = in.train.batch_size, every = 0, progress_every = 50;
  int window = in.train.window;
  double fps = in.train.fps;
  if (auto s = parse_int_option(args, "--steps", 1, 100000000, &steps); !s) return report_error(s.message());
  if (auto s = parse_int_option(args, "--seed", 0, 2147483647, &seed); !s) return report_error(s.message());
  if (auto s = parse_int_option(args, "--threads", 0, 64, &threads); !s) return report_error(s.message());
  if (auto s = parse_int_option(args, "--batch", 1, 4096, &batch); !s) return report_error(s.message());
  if (auto s = parse_double_option(args, "--fps", 1, 1000, &fps); !s) return report_error(s.message());
  if (auto s = parse_int_option(args, "--window", 16, 1024, &window); !s) return report_error(s.message());
  if (auto s = parse_int_option(args, "--checkpoint-every", 0, 100000000, &every); !s) return report_error(s.message());
  if (auto s = parse_int_option(args, "--progress-every", 1, 100000000, &progress_every); !s) return report_error(s.message());
  in.train.seed = static_cast<unsigned long long>(seed);
  in.train.threads = threads;
  in.train.batch_size = batch;
  in.train.window = window;
  in.train.fps = static_cast<float>(fps);
  in.pairing.source.drop_joints = args.all("--source-drop");
  in.pairing.target.drop_joints = args.all("--target-drop");
  if (auto s = parse_ee_map(args, "--source-ee", &in.pairing.source); !s) return report_error(s.message());
  if (auto s = parse_ee_map(args, "--target-ee", &in.pairing.target); !s) return report_error(s.message());
  if (every == 0) every = std::max(100, steps / 10);
  const std::string preview = args.get("--preview");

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

  Result<std::unique_ptr<Trainer>> made = Status::ok();
  if (args.has("--resume")) {
    if (!std::filesystem::exists(out))
      return report_error(format_error(out, 0, "--resume: no model file to continue", "an existing MODEL.p2m", "no file"));
    made = Trainer::resume(out, std::move(in));
  } else {
    made = Trainer::create(std::move(in));
  }
  if (!made) return report_error(made.message());
  Trainer& t = **made;
  const bool tty = isatty(fileno(stdout)) != 0;
  std::printf("%s", t.pairing().description.c_str());
  std::printf("training %s for %d steps (from step %d), batch %d, %d fps\n", variant.c_str(), steps, t.step_count(),
              t.train_config().batch_size, static_cast<int>(t.train_config().fps));
  std::fflush(stdout);

  const double t0 = now_s();
  const int first = t.step_count();
  bool saved_once = false;
  while (t.step_count() < steps) {
    if (auto s = t.step(); !s) {
      if (tty) std::printf("\n");
      return report_error(s.message() + (saved_once || args.has("--resume") ? "; the last good checkpoint is kept in " + out
                                                                            : "; no model file was written"));
    }
    const double rate = (t.step_count() - first) / std::max(1e-9, now_s() - t0);
    if (tty) {
      std::printf("\r%s\x1b[K", progress_line(t, steps, rate).c_str());
      std::fflush(stdout);
    } else if (t.step_count() % progress_every == 0 || t.step_count() == steps) {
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

const CommandRegistrar kRegister{Command{
    "train",
    "train a retargeting model from source clips and target poses",
    "p2m train --source CLIP... --target POSES... --out MODEL.p2m [--steps N] [--seed S] [--threads K] "
    "[--variant p2m|frame-level|no-gan] [--resume]",
    {
        {"--source", true, true, true, "source clips (BVH, glTF/GLB)"},
        {"--target", true, true, true, "target pose files: every BVH frame and glTF keyframe is a pose"},
        {"--out", true, false, false, "the model file to write (.p2m)"},
        {"--steps", true, false, false, "total training steps (default " + std::to_string(kDefaultSteps) + ")"},
        {"--seed", true, false, false, "random seed (default 1)"},
        {"--threads", true, false, false, "compute threads (default: all cores)"},
        {"--variant", true, false, false, "p2m (default), frame-level or no-gan"},
        {"--root-height", true, false, false, "grounded (default: the root's height above the ground) or integrated (METHOD's vertical velocity)"},
        {"--resume", false, false, false, "continue the run saved in --out"},
        {"--batch", true, false, false, "windows per step (default 16)"},
        {"--fps", true, false, false, "the source is resampled to this rate (default 30)"},
        {"--window", true, false, false, "frames per training window, a multiple of 4 (default 64)"},
        {"--source-drop", true, true, true, "source joints to drop (with their subtrees)"},
        {"--target-drop", true, true, true, "target joints to drop (with their subtrees)"},
        {"--source-ee", true, true, false, "ROLE=JOINT: the source chain of ROLE ends at JOINT"},
        {"--target-ee", true, true, false, "ROLE=JOINT: the target chain of ROLE ends at JOINT"},
        {"--checkpoint-every", true, false, false, "steps between checkpoints into --out (default steps/10)"},
        {"--progress-every", true, false, false, "steps between progress lines when not on a terminal (default 50)"},
        {"--preview", true, false, false, "also write a retarget of the first source clip to this BVH"},
    },
    run_train}};

}  // namespace
}  // namespace p2m::app
