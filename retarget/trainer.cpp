// The trainer: builds a run from clips (or a model file), steps it with a per-step RNG derived from the
// seed, rolls a step back on NaN or divergence, retargets clips and saves / loads the .p2m file.
#include "retarget/trainer.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <thread>

#include "engine/analysis.h"
#include "retarget/dataset.h"
#include "retarget/metrics.h"
#include "retarget/model_file.h"
#include "retarget/nn/autograd.h"
#include "retarget/nn/parallel.h"
#include "retarget/retarget_clip.h"

namespace p2m::retarget {
namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Each step draws from its own generator, a function of (seed, step) alone: resuming at step N needs no
// generator state, and a rolled-back step is retried with the same numbers.
nn::Rng step_rng(uint64_t seed, int step) { return nn::Rng(splitmix64(seed ^ splitmix64(static_cast<uint64_t>(step) + 1))); }
nn::Rng init_rng(uint64_t seed) { return nn::Rng(splitmix64(seed), 0x5eed1717ULL); }

int resolve_threads(int t) {
  if (t > 0) return std::min(t, nn::kMaxThreads);
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(hw, 1, nn::kMaxThreads);
}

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
  if (t.threads < 0 || t.threads > nn::kMaxThreads)
    return bad("thread count out of range", "0.." + std::to_string(nn::kMaxThreads), std::to_string(t.threads));
  return Status::ok();
}

StoredParams store_params(const nn::ParamStore& store, const nn::Adam& adam) {
  StoredParams p;
  p.names = store.names();
  for (const nn::Tensor& t : store.params()) {
    std::vector<int> s;
    for (int d = 0; d < t.rank(); ++d) s.push_back(t.dim(d));
    p.shapes.push_back(std::move(s));
  }
  p.values.assign(store.values(), store.values() + store.size());
  auto& a = const_cast<nn::Adam&>(adam);
  p.adam_steps = a.steps();
  if (static_cast<int64_t>(a.m().size()) == store.size()) {
    p.adam_m = a.m();
    p.adam_v = a.v();
  }
  return p;
}

Status restore_params(nn::ParamStore& store, nn::Adam& adam, const StoredParams& p, const std::string& file,
                      const char* what) {
  const StoredParams built = store_params(store, adam);
  if (built.names != p.names || built.shapes != p.shapes || built.values.size() != p.values.size())
    return Status::error(format_error(file, 0, std::string(what) + " do not match the networks the file describes",
                                      std::to_string(built.values.size()) + " weights in " +
                                          std::to_string(built.names.size()) + " tensors",
                                      std::to_string(p.values.size()) + " in " + std::to_string(p.names.size())));
  std::copy(p.values.begin(), p.values.end(), store.values());
  adam.m() = p.adam_m;
  adam.v() = p.adam_v;
  adam.set_steps(p.adam_steps);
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
  ModelFile m;  // everything the file stores except the live weights, pool and history (kept below)
  std::unique_ptr<Networks> net;
  std::unique_ptr<HistoryPool> pool;
  std::optional<Dataset> data;
  std::vector<engine::Clip> source_clips;
  std::vector<LossRecord> history;
  int step = 0;
  double divergence_limit = 1e6;
  int threads = 1;

  Status build_networks(const std::string& where) {
    nn::Rng rng = init_rng(m.train.seed);
    auto n = Networks::build(m.pairing.source.reduced.topology_parents(), m.pairing.target.reduced.topology_parents(),
                             m.model, m.train, rng, m.pairing.source.reduced.chain_continues,
                             m.pairing.target.reduced.chain_continues);
    if (!n) return Status::error(format_error(where, 0, n.message()));
    net = std::move(*n);
    pool = std::make_unique<HistoryPool>(m.train.history_size, m.train.history_probability);
    threads = resolve_threads(m.train.threads);
    return Status::ok();
  }
};

namespace {

// Everything one step may change, so a failed step can be undone.
struct StepBackup {
  std::vector<float> g, p, mo, gm, gv, pm, pv, mm, mv;
  int64_t gs = 0, ps = 0, ms = 0;
  HistoryPool pool;
};

void backup_store(const nn::ParamStore& s, nn::Adam& a, std::vector<float>* v, std::vector<float>* m,
                  std::vector<float>* vv, int64_t* steps) {
  v->assign(s.values(), s.values() + s.size());
  *m = a.m();
  *vv = a.v();
  *steps = a.steps();
}
void restore_store(nn::ParamStore& s, nn::Adam& a, const std::vector<float>& v, const std::vector<float>& m,
                   const std::vector<float>& vv, int64_t steps) {
  std::copy(v.begin(), v.end(), s.values());
  a.m() = m;
  a.v() = vv;
  a.set_steps(steps);
}

// Where a side's own clips put its feet: ground_height over all their frames together.
double side_ground(const SidePairing& side, const std::vector<engine::Motion>& motions) {
  PositionTrack all;
  all.joints = side.reduced.skeleton.joint_count();
  for (const engine::Motion& m : motions) {
    const PositionTrack t = world_track(side.reduced.skeleton, m);
    all.frames += t.frames;
    all.p.insert(all.p.end(), t.p.begin(), t.p.end());
  }
  return ground_height(all, side.feet, engine::up_index(side.up));
}

// Target pose sources pooled on the reduced skeleton; every pose of every file counts.
Result<std::vector<ClipFeatures>> target_features(const Pairing& pairing, const engine::Skeleton& original,
                                                  const std::vector<engine::Clip>& poses, RootAnchor anchor) {
  std::vector<ClipFeatures> out;
  int frames = 0;
  for (const engine::Clip& c : poses) {
    if (c.motion.frame_count() == 0) continue;
    const engine::Motion m = reduced_motion(pairing.target.reduced, original, c.motion, 0);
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

// The anchors of both sides' velocity slots (none: the method's integrated slot).
static RootAnchor source_anchor(const ModelFile& m) {
  if (!m.model.grounded_root) return {};
  return {engine::up_index(m.pairing.source.up), m.source_ground};
}
static RootAnchor target_anchor(const ModelFile& m) {
  if (!m.model.grounded_root) return {};
  return {engine::up_index(m.pairing.target.up), m.target_ground};
}

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;

// Shared by create and resume: checks the inputs against `skeletons` (the first clips, or the model's),
// builds features, statistics and the dataset. With `stored`, the run's own statistics are reused.
static Status prepare_data(Trainer::Impl& impl, const TrainerInputs& in, bool use_stored_stats) {
  const ModelFile& m = impl.m;
  for (const engine::Clip& c : in.source_clips) {
    if (auto s = check_same_skeleton(m.source_skeleton, c, "the model's source skeleton"); !s) return s;
    if (auto s = check_finite(c); !s) return s;
  }
  for (const engine::Clip& c : in.target_poses) {
    if (auto s = check_same_skeleton(m.target_skeleton, c, "the model's target skeleton"); !s) return s;
    if (auto s = check_finite(c); !s) return s;
  }
  std::vector<engine::Motion> motions;
  std::vector<std::string> names;
  for (const engine::Clip& c : in.source_clips) {
    motions.push_back(reduced_motion(m.pairing.source.reduced, m.source_skeleton, c.motion, m.train.fps));
    names.push_back(clip_label(c));
  }
  if (!use_stored_stats) {
    // Each side's ground from its own data: the source's clips, the target's poses.
    impl.m.source_ground = side_ground(m.pairing.source, motions);
    std::vector<engine::Motion> pose_motions;
    for (const engine::Clip& c : in.target_poses)
      if (c.motion.frame_count() > 0)
        pose_motions.push_back(reduced_motion(m.pairing.target.reduced, m.target_skeleton, c.motion, 0));
    impl.m.target_ground = side_ground(m.pairing.target, pose_motions);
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
  auto data = build_dataset(m.pairing, motions, feats, names, *poses, src, dst, m.train, m.model.grounded_root);
  if (!data) return data.status();
  impl.data = std::move(*data);
  impl.m.source_stats = src;
  impl.m.target_stats = dst;
  impl.m.target_poses = std::move(*poses);
  impl.m.target_constant = constant_joints(impl.m.target_poses);
  // The retargeted root starts at the target poses' mean root position (its height is what matters).
  engine::Vec3 root{};
  int n = 0;
  for (const engine::Clip& c : in.target_poses) {
    const engine::Motion rm = reduced_motion(m.pairing.target.reduced, m.target_skeleton, c.motion, 0);
    for (int f = 0; f < rm.frame_count(); ++f, ++n) root += rm.root_translation(f);
  }
  impl.m.target_root_rest = n ? root / n : engine::Vec3{};
  impl.source_clips = in.source_clips;
  impl.divergence_limit = in.divergence_limit;
  return Status::ok();
}

Result<std::unique_ptr<Trainer>> Trainer::create(TrainerInputs in) {
  if (in.source_clips.empty()) return Status::error(format_error("train", 0, "no source clips", "at least one", "none"));
  if (in.target_poses.empty()) return Status::error(format_error("train", 0, "no target pose files", "at least one", "none"));
  if (auto s = check_config(in.train, "train"); !s) return s;
  // The pairing reads ground contact and axes from a reference pose: the first clip (in order) whose
  // first frame pairs, so a clip that starts lying down does not decide the run.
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
  Result<Pairing> pairing = Status::error("no pairing");
  for (const engine::Clip& c : in.source_clips) {
    if (c.motion.frame_count() == 0 || !check_same_skeleton(s0.skeleton, c, "")) continue;  // reported later
    auto p = pair_skeletons(c.skeleton, c.motion, t0->skeleton, t0->motion, in.pairing, clip_label(c), clip_label(*t0));
    const bool first = &c == &in.source_clips.front();
    if (p || first) pairing = std::move(p);
    if (pairing) break;
  }
  if (!pairing) return pairing.status();
  auto impl = std::make_unique<Impl>();
  impl->m.model = in.model;
  impl->m.train = in.train;
  impl->m.pairing_options = in.pairing;
  impl->m.source_skeleton = s0.skeleton;
  impl->m.target_skeleton = t0->skeleton;
  impl->m.pairing = std::move(*pairing);
  if (auto s = prepare_data(*impl, in, false); !s) return s;
  if (auto s = impl->build_networks(clip_label(s0)); !s) return s;
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

static Result<std::unique_ptr<Trainer::Impl>> impl_from_file(const std::string& path) {
  auto file = read_model_file(path);
  if (!file) return file.status();
  auto impl = std::make_unique<Trainer::Impl>();
  impl->m = std::move(*file);
  if (auto s = impl->build_networks(path); !s) return s;
  Networks& n = *impl->net;
  if (auto s = restore_params(n.generator_params, *n.opt_generators, impl->m.generator, path, "generator weights"); !s) return s;
  if (auto s = restore_params(n.pose_params, *n.opt_pose, impl->m.pose, path, "pose discriminator weights"); !s) return s;
  if (auto s = restore_params(n.motion_params, *n.opt_motion, impl->m.motion, path, "motion discriminator weights"); !s)
    return s;
  restore_pool(impl->pool->pose, impl->m.pool_pose);
  restore_pool(impl->pool->motion, impl->m.pool_motion);
  impl->step = impl->m.step;
  impl->history = std::move(impl->m.history);
  impl->m.generator = impl->m.pose = impl->m.motion = StoredParams{};  // live copies are in the networks
  impl->m.pool_pose.clear();
  impl->m.pool_motion.clear();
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
  // The run continues with the file's configuration; only the thread count may change.
  (*impl)->m.train.threads = in.train.threads;
  (*impl)->threads = resolve_threads(in.train.threads);
  if (auto s = prepare_data(**impl, in, true); !s) return s;
  return std::unique_ptr<Trainer>(new Trainer(std::move(*impl)));
}

Status Trainer::step() {
  Impl& s = *impl_;
  if (!s.data) return Status::error(format_error("train", 0, "this model was loaded without its training data",
                                                 "a trainer from create() or resume()", "a loaded model"));
  nn::set_num_threads(s.threads);
  Networks& n = *s.net;
  StepBackup b;
  backup_store(n.generator_params, *n.opt_generators, &b.g, &b.gm, &b.gv, &b.gs);
  backup_store(n.pose_params, *n.opt_pose, &b.p, &b.pm, &b.pv, &b.ps);
  backup_store(n.motion_params, *n.opt_motion, &b.mo, &b.mm, &b.mv, &b.ms);
  b.pool = *s.pool;

  nn::Rng rng = step_rng(s.m.train.seed, s.step);
  const Batch batch = s.data->sample(s.m.train.batch_size, rng);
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
    restore_store(n.generator_params, *n.opt_generators, b.g, b.gm, b.gv, b.gs);
    restore_store(n.pose_params, *n.opt_pose, b.p, b.pm, b.pv, b.ps);
    restore_store(n.motion_params, *n.opt_motion, b.mo, b.mm, b.mv, b.ms);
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
const Pairing& Trainer::pairing() const { return impl_->m.pairing; }
const ModelConfig& Trainer::model_config() const { return impl_->m.model; }
const TrainConfig& Trainer::train_config() const { return impl_->m.train; }
bool Trainer::can_train() const { return impl_->data.has_value(); }
const engine::Skeleton& Trainer::source_skeleton() const { return impl_->m.source_skeleton; }
const engine::Skeleton& Trainer::target_skeleton() const { return impl_->m.target_skeleton; }
double Trainer::source_ground() const { return impl_->m.source_ground; }
double Trainer::target_ground() const { return impl_->m.target_ground; }
const std::vector<engine::Clip>& Trainer::source_clips() const { return impl_->source_clips; }

std::vector<engine::Motion> Trainer::target_pose_motions() const {
  std::vector<engine::Motion> out;
  for (const ClipFeatures& f : impl_->m.target_poses) {
    auto m = features_to_motion(impl_->m.pairing.target.reduced.skeleton, f, impl_->m.target_root_rest,
                                target_anchor(impl_->m));
    if (m) out.push_back(std::move(*m));
  }
  return out;
}

std::vector<float> Trainer::weights() const {
  const Networks& n = *impl_->net;
  std::vector<float> w;
  for (const nn::ParamStore* s : {&n.generator_params, &n.pose_params, &n.motion_params})
    w.insert(w.end(), s->values(), s->values() + s->size());
  return w;
}

Result<RetargetDetail> Trainer::retarget_detailed(const engine::Clip& clip) const {
  const Impl& s = *impl_;
  const ModelFile& m = s.m;
  if (auto st = check_same_skeleton(m.source_skeleton, clip, "the model's source skeleton"); !st) return st;
  if (auto st = check_finite(clip); !st) return st;
  if (clip.motion.frame_count() < 2)
    return Status::error(format_error(clip_label(clip), 0, "too few frames to retarget", "at least 2",
                                      std::to_string(clip.motion.frame_count())));
  RetargetDetail out;
  out.source_reduced = reduced_motion(m.pairing.source.reduced, m.source_skeleton, clip.motion, m.train.fps);
  const ClipFeatures raw =
      motion_features(m.pairing.source.reduced.skeleton, out.source_reduced, m.train.fps, true, source_anchor(m));
  ClipFeatures x = raw;
  normalise(m.source_stats, &x);
  // Fully convolutional: pad in time (repeating the last frame) to a length the strided layers divide,
  // at least one training window, and crop afterwards.
  int multiple = 1;
  if (m.model.temporal_scaling)
    for (int l = 0; l < m.model.layers; ++l) multiple *= m.model.encoder_stride;
  const int frames = x.frames;
  int padded = std::max(frames, m.train.window);
  padded = (padded + multiple - 1) / multiple * multiple;
  const int cs = x.channels();
  nn::Tensor input = nn::Tensor::empty(nn::Shape{1, cs, padded});
  for (int c = 0; c < cs; ++c)
    for (int t = 0; t < padded; ++t) input.data()[static_cast<size_t>(c) * padded + t] = x.data[static_cast<size_t>(std::min(t, frames - 1)) * cs + c];
  nn::Tensor y;
  {
    nn::set_num_threads(s.threads);
    nn::NoGradGuard no_grad;
    y = s.net->g->forward(input);
  }
  ClipFeatures out_f;
  out_f.slots = m.pairing.target.reduced.skeleton.joint_count() + 1;
  out_f.frames = frames;
  out_f.fps = m.train.fps;
  const int ct = out_f.channels();
  out_f.data.resize(static_cast<size_t>(frames) * ct);
  for (int c = 0; c < ct; ++c)
    for (int t = 0; t < frames; ++t) out_f.data[static_cast<size_t>(t) * ct + c] = y.data()[static_cast<size_t>(c) * padded + t];
  denormalise(m.target_stats, &out_f);
  const int tv = out_f.velocity_slot(), sv = raw.velocity_slot();
  const double ratio = m.pairing.target_over_source_h();
  for (int t = 0; t < frames; ++t) {
    float* row = out_f.data.data() + static_cast<size_t>(t) * ct;
    for (size_t k = 0; k < m.target_constant.joints.size(); ++k)
      for (int c = 0; c < kChannelsPerSlot; ++c) row[m.target_constant.joints[k] * kChannelsPerSlot + c] = m.target_constant.values[k][c];
    if (m.model.variant == Variant::kFrameLevel) {
      // METHOD section 5: the frame-level baseline copies the source root rotation and scales its velocity.
      for (int c = 0; c < kChannelsPerSlot; ++c) row[c] = raw.at(t, 0, c);
      for (int c = 0; c < 3; ++c) row[tv * kChannelsPerSlot + c] = static_cast<float>(raw.at(t, sv, c) * ratio);
    }
  }
  engine::Vec3 start = out.source_reduced.root_translation(0) * ratio;
  const int up = engine::up_index(m.pairing.target.up);
  start[up] = m.target_root_rest[up];
  auto motion = features_to_motion(m.pairing.target.reduced.skeleton, out_f, start, target_anchor(m));
  if (!motion) return Status::error(format_error(clip_label(clip), 0, "retarget failed: " + motion.message()));
  out.target_reduced = std::move(*motion);
  out.clip.source = clip.source;
  out.clip.name = clip.name.empty() ? "retargeted" : clip.name + " (retargeted)";
  out.clip.skeleton = m.target_skeleton;
  out.clip.motion = expand_to_original(m.pairing.target.reduced, m.target_skeleton, out.target_reduced);
  return out;
}

Result<engine::Clip> Trainer::retarget(const engine::Clip& clip) const {
  auto d = retarget_detailed(clip);
  if (!d) return d.status();
  return std::move(d->clip);
}

Status Trainer::save(const std::string& path) const {
  const Impl& s = *impl_;
  ModelFile f = s.m;
  const Networks& n = *s.net;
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
