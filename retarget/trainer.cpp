// The trainer: builds a run from clips (or a model file), steps it with a per-step RNG derived from the
// seed, rolls a step back on NaN or divergence, retargets clips and saves / loads the .p2m file.
#include "retarget/trainer.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <thread>

#include "engine/analysis.h"
#include "retarget/dataset.h"
#include "retarget/learning_rate.h"
#include "retarget/metrics.h"
#include "retarget/mirror.h"
#include "retarget/model_file.h"
#include "retarget/nn/autograd.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/rng.h"

namespace p2m::retarget {
namespace {

using nn::splitmix64;

// Each step draws from its own generator, a function of (seed, step) alone: resuming at step N needs no
// generator state, and a rolled-back step is retried with the same numbers.
nn::Rng step_rng(uint64_t seed, int step) { return nn::Rng(splitmix64(seed ^ splitmix64(static_cast<uint64_t>(step) + 1))); }

Status check_config(const TrainConfig& t, const std::string& where) {
  auto bad = [&](const std::string& what, const std::string& expected, const std::string& found) {
    return Status::error(format_error(where, 0, what, expected, found));
  };
  if (t.batch_size < 1 || t.batch_size > 4096) return bad("batch size out of range", "1..4096", std::to_string(t.batch_size));
  if (t.window < 16 || t.window % 4 != 0 || t.window > 1024)
    return bad("window out of range", "a multiple of 4 in 16..1024", std::to_string(t.window));
  if (!(t.fps >= 1 && t.fps <= 1000)) return bad("training fps out of range", "1..1000", std::to_string(t.fps));
  if (!(t.learning_rate > 0) || !std::isfinite(t.learning_rate))
    return bad("learning rate out of range", "a positive number", std::to_string(t.learning_rate));
  if (static_cast<int>(t.learning_rate_schedule) < 0 || static_cast<int>(t.learning_rate_schedule) >= kLearningRateScheduleCount)
    return bad("unknown learning rate schedule", "0.." + std::to_string(kLearningRateScheduleCount - 1),
               std::to_string(static_cast<int>(t.learning_rate_schedule)));
  if (t.learning_rate_schedule == LearningRateSchedule::kLinearDecay && t.schedule_steps < 1)
    return bad("a decaying learning rate needs the run's budget", "schedule steps >= 1", std::to_string(t.schedule_steps));
  if (t.threads < 0 || t.threads > nn::kMaxThreads)
    return bad("thread count out of range", "0.." + std::to_string(nn::kMaxThreads), std::to_string(t.threads));
  return Status::ok();
}

// Replays stored windows into an empty pool: below capacity, a query stores each window in order and
// draws no random numbers.
void restore_pool(WindowPool& pool, const std::vector<std::vector<float>>& windows) {
  if (windows.empty()) return;
  const int per = static_cast<int>(windows.front().size());
  nn::Tensor t = nn::Tensor::empty(nn::Shape{static_cast<int>(windows.size()), per});
  for (size_t i = 0; i < windows.size(); ++i) std::copy(windows[i].begin(), windows[i].end(), t.data() + i * per);
  nn::Rng unused;
  pool.query(t, unused);
}

bool all_finite(const float* p, int64_t n) {
  for (int64_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}

std::string clip_label(const engine::Clip& c) { return c.source.empty() ? c.name : c.source; }

}  // namespace

const char* training_state_name(TrainingState s) {
  switch (s) {
    case TrainingState::kIdle: return "idle";
    case TrainingState::kRunning: return "running";
    case TrainingState::kPaused: return "paused";
    case TrainingState::kStopped: return "stopped";
    case TrainingState::kFinished: return "finished";
    case TrainingState::kFailed: return "failed";
  }
  return "unknown";
}

struct Trainer::Impl {
  std::optional<Model> model;  // the file's description and the networks (live weights)
  std::unique_ptr<HistoryPool> pool;
  std::optional<Dataset> data;
  std::vector<engine::Clip> source_clips;
  std::vector<LossRecord> history;
  int step = 0;
  double divergence_limit = 1e6;
  nn::MatmulPrecision precision = nn::MatmulPrecision::kFp32;  // resolved

  ModelFile& spec() { return model->spec(); }
  const ModelFile& spec() const { return model->spec(); }
};

namespace {

// One parameter group and its Adam state, as they were before a step.
struct GroupBackup {
  std::vector<float> values, adam_m, adam_v;
  int64_t adam_steps = 0;
};

GroupBackup backup_group(const nn::ParamStore& s, nn::Adam& a) {
  GroupBackup b;
  b.values.assign(s.values(), s.values() + s.size());
  b.adam_m = a.m();
  b.adam_v = a.v();
  b.adam_steps = a.steps();
  return b;
}
void restore_group(nn::ParamStore& s, nn::Adam& a, const GroupBackup& b) {
  std::copy(b.values.begin(), b.values.end(), s.values());
  a.m() = b.adam_m;
  a.v() = b.adam_v;
  a.set_steps(b.adam_steps);
}

// Everything one step may change, so a failed step can be undone.
struct StepBackup {
  GroupBackup generators, pose_discriminator, motion_discriminator;
  HistoryPool pool;
};

// Where a side's own clips put its feet: ground_height over all their frames together.
double side_ground(const SidePairing& side, const std::vector<engine::Motion>& motions) {
  return ground_height(world_track(side.reduced.skeleton, motions), side.feet,
                       engine::up_index(kReducedUp));  // reduced: canonical, Y-up
}

// A side's body frame (features.h body_frame) over all the side's files on its reduced skeleton.
engine::Quat side_frame(const Pairing& pairing, const SidePairing& side, const engine::Skeleton& original,
                        const std::vector<engine::Clip>& files) {
  std::vector<engine::Motion> motions;
  for (const engine::Clip& f : files)
    motions.push_back(reduce_and_resample(side.reduced, original,
                                     f.motion.frame_count() > 0 ? f.motion : engine::Motion::rest_pose(original), 0));
  int head = -1;
  for (size_t i = 0; i < pairing.ee_roles.size(); ++i)
    if (pairing.ee_roles[i] == Role::kHead) head = side.end_effectors[i];
  return body_frame(side.reduced.skeleton, motions, head, engine::up_index(kReducedUp));  // reduced: Y-up
}

// Target pose sources pooled on the reduced skeleton; every pose of every file counts.
Result<std::vector<ClipFeatures>> target_features(const Pairing& pairing, const engine::Skeleton& original,
                                                  const std::vector<engine::Clip>& poses, RootAnchor anchor) {
  std::vector<ClipFeatures> out;
  int frames = 0;
  for (const engine::Clip& c : poses) {
    if (c.motion.frame_count() == 0) continue;
    const engine::Motion m = reduce_and_resample(pairing.target.reduced, original, c.motion, 0);
    ClipFeatures f = motion_features(pairing.target.reduced.skeleton, m, m.fps(), false, anchor);
    if (!all_finite(f.data.data(), static_cast<int64_t>(f.data.size())))
      return Status::error(format_error(clip_label(c), 0, "a pose has non-finite values", "finite numbers", "NaN or Inf"));
    frames += f.frames;
    out.push_back(std::move(f));
  }
  if (frames == 0)
    return Status::error(format_error(poses.empty() ? "target" : clip_label(poses.front()), 0,
                                      "the target files hold no usable poses", "at least one frame or keyframe",
                                      "none"));
  return out;
}

}  // namespace

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;

// Shared by create and resume: checks the inputs against `skeletons` (the first clips, or the model's),
// builds features, statistics and the dataset. With `stored`, the run's own statistics are reused.
static Status prepare_data(Trainer::Impl& impl, const TrainerInputs& in, bool use_stored_stats) {
  if (std::string why; !nn::resolve_precision(in.precision, &impl.precision, &why))
    return Status::error(format_error("train", 0, "precision bf16 unavailable", "a CPU with avx512_bf16, or precision auto or fp32",
                                      "no AVX-512 BF16 on this CPU"));
  ModelFile& spec = impl.spec();
  const ModelFile& m = spec;
  for (const engine::Clip& c : in.source_clips) {
    if (auto s = check_same_skeleton(m.source_skeleton, c, "the model's source skeleton"); !s) return s;
    if (auto s = check_finite(c); !s) return s;
    if (auto s = check_resampled_length(c, m.train.fps); !s) return s;
  }
  for (const engine::Clip& c : in.target_poses) {
    if (auto s = check_same_skeleton(m.target_skeleton, c, "the model's target skeleton"); !s) return s;
    if (auto s = check_finite(c); !s) return s;
  }
  std::vector<engine::Motion> motions;
  std::vector<std::string> names;
  for (const engine::Clip& c : in.source_clips) {
    motions.push_back(reduce_and_resample(m.pairing.source.reduced, m.source_skeleton, c.motion, m.train.fps));
    names.push_back(clip_label(c));
  }
  // Every clip also mirrored left/right (mirror.h) when the source's skeleton is symmetric: five
  // clips that all lead with one fore leg otherwise teach only that lead.
  if (const std::optional<MirrorMap> mirror = mirror_map(m.pairing.source)) {
    const size_t clips = motions.size();
    for (size_t i = 0; i < clips; ++i) {
      motions.push_back(mirror_motion(m.pairing.source.reduced.skeleton, *mirror, motions[i]));
      names.push_back(names[i] + " (mirrored)");
    }
  }
  if (!use_stored_stats) {
    // Each side's ground from its own data: the source's clips, the target's poses.
    spec.source_ground = side_ground(m.pairing.source, motions);
    std::vector<engine::Motion> pose_motions;
    for (const engine::Clip& c : in.target_poses)
      if (c.motion.frame_count() > 0)
        pose_motions.push_back(reduce_and_resample(m.pairing.target.reduced, m.target_skeleton, c.motion, 0));
    spec.target_ground = side_ground(m.pairing.target, pose_motions);
  }
  std::vector<ClipFeatures> feats;
  for (const engine::Motion& rm : motions)
    feats.push_back(motion_features(m.pairing.source.reduced.skeleton, rm, m.train.fps, true, source_anchor(m)));
  auto poses = target_features(m.pairing, m.target_skeleton, in.target_poses, target_anchor(m));
  if (!poses) return poses.status();
  NormStats src = m.source_stats, dst = m.target_stats;
  if (!use_stored_stats) {
    src = compute_stats(feats);
    dst = compute_stats(*poses);
    couple_target_stats(src, &dst, m.pairing.target_over_source_h(), target_anchor(m).up_axis);
  }
  auto data = build_dataset(m.pairing, motions, feats, names, *poses, src, dst, m.train, source_anchor(m), target_anchor(m));
  if (!data) return data.status();
  impl.data = std::move(*data);
  spec.source_stats = src;
  spec.target_stats = dst;
  spec.target_poses = std::move(*poses);
  spec.target_constant = constant_joints(spec.target_poses);
  // The retargeted root starts at the target poses' mean root position (its height is what matters).
  engine::Vec3 root{};
  int n = 0;
  for (const engine::Clip& c : in.target_poses) {
    const engine::Motion rm = reduce_and_resample(m.pairing.target.reduced, m.target_skeleton, c.motion, 0);
    for (int f = 0; f < rm.frame_count(); ++f, ++n) root += rm.root_translation(f);
  }
  spec.target_root_rest = n ? root / n : engine::Vec3{};
  impl.source_clips = in.source_clips;
  impl.divergence_limit = in.divergence_limit;
  return Status::ok();
}

Result<std::unique_ptr<Trainer>> Trainer::create(TrainerInputs in) {
  if (in.source_clips.empty()) return Status::error(format_error("train", 0, "no source clips", "at least one", "none"));
  if (in.target_poses.empty()) return Status::error(format_error("train", 0, "no target pose files", "at least one", "none"));
  if (auto s = check_config(in.train, "train"); !s) return s;
  const engine::Clip& s0 = in.source_clips.front();
  if (s0.motion.frame_count() == 0)
    return Status::error(format_error(clip_label(s0), 0, "the source clip has no frames", "frames", "none"));
  const engine::Clip* t0 = nullptr;
  for (const engine::Clip& c : in.target_poses)
    if (c.motion.frame_count() > 0) {
      t0 = &c;
      break;
    }
  if (!t0)
    return Status::error(format_error(clip_label(in.target_poses.front()), 0, "the target files hold no usable poses",
                                      "at least one frame or keyframe", "none"));
  // Each side is judged over all its files together (a clip that starts lying down, one odd clip).
  for (const engine::Clip& c : in.source_clips)
    if (auto s = check_same_skeleton(s0.skeleton, c, "the model's source skeleton"); !s) return s;
  for (const engine::Clip& c : in.target_poses)
    if (auto s = check_same_skeleton(t0->skeleton, c, "the model's target skeleton"); !s) return s;
  Result<Pairing> pairing = pair_skeletons(in.source_clips, in.target_poses, in.pairing);
  if (!pairing) return pairing.status();
  ModelFile spec;
  spec.model = in.model;
  spec.train = in.train;
  spec.pairing_options = in.pairing;
  spec.source_skeleton = s0.skeleton;
  spec.target_skeleton = t0->skeleton;
  spec.pairing = std::move(*pairing);
  // The body frames over all the files of each side (features.h body_frame: standing frames only).
  spec.source_frame = side_frame(spec.pairing, spec.pairing.source, s0.skeleton, in.source_clips);
  spec.target_frame = side_frame(spec.pairing, spec.pairing.target, t0->skeleton, in.target_poses);
  auto model = Model::build(std::move(spec), clip_label(s0));
  if (!model) return model.status();
  auto impl = std::make_unique<Impl>();
  impl->model = std::move(*model);
  impl->pool = std::make_unique<HistoryPool>(in.train.history_size, in.train.history_probability);
  if (auto s = prepare_data(*impl, in, false); !s) return s;
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

static Result<std::unique_ptr<Trainer::Impl>> impl_from_file(const std::string& path) {
  auto model = Model::load(path);
  if (!model) return model.status();
  auto impl = std::make_unique<Trainer::Impl>();
  impl->model = std::move(*model);
  ModelFile& m = impl->spec();
  impl->pool = std::make_unique<HistoryPool>(m.train.history_size, m.train.history_probability);
  restore_pool(impl->pool->pose, m.pool_pose);
  restore_pool(impl->pool->motion, m.pool_motion);
  impl->step = m.step;
  impl->history = std::move(m.history);
  m.history.clear();
  m.pool_pose.clear();
  m.pool_motion.clear();
  return impl;
}

Result<std::unique_ptr<Trainer>> Trainer::load_model(const std::string& path) {
  auto impl = impl_from_file(path);
  if (!impl) return impl.status();
  return std::unique_ptr<Trainer>(new Trainer(std::move(*impl)));
}

Result<std::unique_ptr<Trainer>> Trainer::resume(const std::string& path, TrainerInputs in) {
  auto impl = impl_from_file(path);
  if (!impl) return impl.status();
  if (in.source_clips.empty()) return Status::error(format_error("train", 0, "no source clips", "at least one", "none"));
  // The run continues with the file's configuration; only the thread count and the end of a decaying
  // rate's budget may change.
  (*impl)->model->set_threads(in.train.threads);
  // A decaying rate reaches zero at the end of the budget: resumed for a larger budget, the decay stretches
  // to the new end (the rate rises again from where it was), or the added steps would not move the weights.
  TrainConfig& file_train = (*impl)->spec().train;
  file_train.schedule_steps = std::max(file_train.schedule_steps, in.train.schedule_steps);
  if (auto s = prepare_data(**impl, in, true); !s) return s;
  return std::unique_ptr<Trainer>(new Trainer(std::move(*impl)));
}

Status Trainer::step() {
  Impl& s = *impl_;
  if (!s.data) return Status::error(format_error("train", 0, "this model was loaded without its training data",
                                                 "a trainer from create() or resume()", "a loaded model"));
  nn::set_num_threads(s.model->threads());
  Networks& n = s.model->networks();
  const StepBackup b{backup_group(n.generator_params, *n.opt_generators), backup_group(n.pose_params, *n.opt_pose),
                     backup_group(n.motion_params, *n.opt_motion), *s.pool};

  nn::Rng rng = step_rng(s.spec().train.seed, s.step);
  const Batch batch = s.data->sample(s.spec().train.batch_size, rng);
  const nn::PrecisionGuard products(s.precision);
  const float rate = learning_rate_at(s.spec().train, s.step);
  for (nn::Adam* opt : {n.opt_generators.get(), n.opt_pose.get(), n.opt_motion.get()}) opt->options().lr = rate;
  const IterationLosses l = train_iteration(n, batch, *s.pool, rng);

  std::string problem;
  const float totals[] = {l.generator_total, l.discriminator_pose_total, l.discriminator_motion_total};
  for (float v : totals) {
    if (!std::isfinite(v)) problem = "a loss is NaN or infinite";
    else if (problem.empty() && std::fabs(v) > s.divergence_limit)
      problem = "a loss exceeds " + std::to_string(s.divergence_limit) + " (" + std::to_string(v) + ")";
  }
  if (problem.empty() && (!all_finite(n.generator_params.values(), n.generator_params.size()) ||
                          !all_finite(n.pose_params.values(), n.pose_params.size()) ||
                          !all_finite(n.motion_params.values(), n.motion_params.size())))
    problem = "a weight became NaN or infinite";
  if (!problem.empty()) {
    restore_group(n.generator_params, *n.opt_generators, b.generators);
    restore_group(n.pose_params, *n.opt_pose, b.pose_discriminator);
    restore_group(n.motion_params, *n.opt_motion, b.motion_discriminator);
    *s.pool = b.pool;
    return Status::error(format_error("training", 0,
                                      "diverged at step " + std::to_string(s.step + 1) + ": " + problem +
                                          "; the weights of step " + std::to_string(s.step) + " are kept"));
  }
  ++s.step;
  s.history.push_back({s.step, l});
  return Status::ok();
}

int Trainer::step_count() const { return impl_->step; }
const LossRecord& Trainer::last_losses() const {
  static const LossRecord kNone{};
  return impl_->history.empty() ? kNone : impl_->history.back();
}
const std::vector<LossRecord>& Trainer::history() const { return impl_->history; }
const Pairing& Trainer::pairing() const { return impl_->spec().pairing; }
const ModelConfig& Trainer::model_config() const { return impl_->spec().model; }
const TrainConfig& Trainer::train_config() const { return impl_->spec().train; }
nn::MatmulPrecision Trainer::precision() const { return impl_->precision; }
bool Trainer::can_train() const { return impl_->data.has_value(); }
const engine::Skeleton& Trainer::source_skeleton() const { return impl_->spec().source_skeleton; }
const engine::Skeleton& Trainer::target_skeleton() const { return impl_->spec().target_skeleton; }
const std::vector<engine::Clip>& Trainer::source_clips() const { return impl_->source_clips; }
const Model& Trainer::model() const { return *impl_->model; }
std::vector<engine::Motion> Trainer::target_pose_motions() const { return impl_->model->target_pose_motions(); }

std::vector<float> Trainer::weights() const {
  const Networks& n = impl_->model->networks();
  std::vector<float> w;
  for (const nn::ParamStore* s : {&n.generator_params, &n.pose_params, &n.motion_params})
    w.insert(w.end(), s->values(), s->values() + s->size());
  return w;
}

Result<RetargetDetail> Trainer::retarget_detailed(const engine::Clip& clip, RetargetOptions options) const {
  return impl_->model->retarget_detailed(clip, options);
}

Result<engine::Clip> Trainer::retarget(const engine::Clip& clip, RetargetOptions options) const {
  return impl_->model->retarget(clip, options);
}

Status Trainer::save(const std::string& path) const {
  const Impl& s = *impl_;
  ModelFile f = s.spec();
  const Networks& n = s.model->networks();
  f.generator = store_params(n.generator_params, *n.opt_generators);
  f.pose = store_params(n.pose_params, *n.opt_pose);
  f.motion = store_params(n.motion_params, *n.opt_motion);
  f.step = s.step;
  f.history = s.history;
  f.pool_pose = s.pool->pose.windows();
  f.pool_motion = s.pool->motion.windows();
  return write_model_file(path, f);
}

}  // namespace p2m::retarget
