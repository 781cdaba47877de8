// Inference: the networks a model file describes, and retarget() as its named steps top to bottom.
#include "retarget/model.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "engine/analysis.h"
#include "engine/kinematics.h"
#include "retarget/dataset.h"
#include "retarget/foot_lock_retarget.h"
#include "retarget/ground_clearance.h"
#include "retarget/metrics.h"
#include "retarget/nn/autograd.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/rng.h"
#include "retarget/retarget_clip.h"

namespace p2m::retarget {
namespace {

using nn::splitmix64;

int resolve_threads(int t) {
  if (t > 0) return std::min(t, nn::kMaxThreads);
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(hw, 1, nn::kMaxThreads);
}

std::string clip_label(const engine::Clip& c) { return c.source.empty() ? c.name : c.source; }

// The motion's frames [0, count) with frame 0 repeated where the motion is shorter, at `frame_time_s`: a
// single pose becomes a held pose, and a held pose's retarget its first frame again.
engine::Motion frames_of_first(const engine::Motion& motion, const engine::Skeleton& skeleton, int count, double frame_time_s) {
  const engine::MotionDesc& in = motion.desc();
  engine::MotionDesc d;
  d.frame_time_s = frame_time_s;
  d.frame_count = count;
  d.joint_count = in.joint_count;
  const size_t joints = static_cast<size_t>(in.joint_count);
  for (int f = 0; f < count; ++f) {
    const size_t from = static_cast<size_t>(f < in.frame_count ? f : 0) * joints;
    d.local_translations.insert(d.local_translations.end(), in.local_translations.begin() + from,
                                in.local_translations.begin() + from + joints);
    d.local_rotations.insert(d.local_rotations.end(), in.local_rotations.begin() + from, in.local_rotations.begin() + from + joints);
  }
  auto built = engine::Motion::build(std::move(d), skeleton, "held pose");
  return built ? *built : motion;  // frames of a valid motion on its own skeleton cannot fail
}

}  // namespace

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

Model::Model(ModelFile spec, std::unique_ptr<Networks> net, int threads)
    : spec_(std::move(spec)), net_(std::move(net)), threads_(threads) {}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

void Model::set_threads(int threads) {
  spec_.train.threads = threads;
  threads_ = resolve_threads(threads);
}

Result<Model> Model::build(ModelFile spec, const std::string& where) {
  // The networks' initial weights are a function of the seed alone (a fresh run and its resume agree).
  nn::Rng rng(splitmix64(spec.train.seed), 0x5eed1717ULL);
  auto n = Networks::build(spec.pairing.source.reduced.topology_parents(), spec.pairing.target.reduced.topology_parents(),
                           spec.model, spec.train, rng, spec.pairing.source.reduced.chain_continues,
                           spec.pairing.target.reduced.chain_continues);
  if (!n) return Status::error(format_error(where, 0, n.message()));
  Networks& net = **n;
  if (!spec.generator.names.empty()) {
    if (auto s = restore_params(net.generator_params, *net.opt_generators, spec.generator, where, "generator weights"); !s)
      return s;
    if (auto s = restore_params(net.pose_params, *net.opt_pose, spec.pose, where, "pose discriminator weights"); !s)
      return s;
    if (auto s = restore_params(net.motion_params, *net.opt_motion, spec.motion, where, "motion discriminator weights"); !s)
      return s;
    spec.generator = spec.pose = spec.motion = StoredParams{};  // the live copies are in the networks
  }
  const int threads = resolve_threads(spec.train.threads);
  return Model(std::move(spec), std::move(*n), threads);
}

Result<Model> Model::load(const std::string& path) {
  auto file = read_model_file(path);
  if (!file) return file.status();
  return build(std::move(*file), path);
}

std::vector<engine::Motion> Model::target_pose_motions() const {
  std::vector<engine::Motion> out;
  for (const ClipFeatures& f : spec_.target_poses) {
    auto m = features_to_motion(spec_.pairing.target.reduced.skeleton, f, spec_.target_root_rest, target_anchor(spec_));
    if (m) out.push_back(std::move(*m));
  }
  return out;
}

double Model::target_floor() const {
  const SidePairing& t = spec_.pairing.target;
  const int up = engine::up_index(t.up);
  const std::vector<int> feet = t.file_feet();
  const std::vector<int> body = joints_not_below_feet(spec_.target_skeleton, feet);
  std::vector<double> below_feet;  // per pose frame: lowest body joint minus lowest foot, when under it
  for (const engine::Motion& m : target_pose_motions()) {
    const engine::Motion file = expand_to_original(t.reduced, spec_.target_skeleton, m);
    const std::vector<engine::Vec3> world = engine::clip_world_positions(spec_.target_skeleton, file);
    const size_t n = static_cast<size_t>(spec_.target_skeleton.joint_count());
    for (int f = 0; f < file.frame_count(); ++f) {
      double low_foot = std::numeric_limits<double>::infinity(), low_body = low_foot;
      for (int j : feet) low_foot = std::min(low_foot, world[static_cast<size_t>(f) * n + static_cast<size_t>(j)][up]);
      for (int j : body) low_body = std::min(low_body, world[static_cast<size_t>(f) * n + static_cast<size_t>(j)][up]);
      if (std::isfinite(low_foot) && std::isfinite(low_body)) below_feet.push_back(std::min(0.0, low_body - low_foot));
    }
  }
  if (below_feet.empty()) return spec_.target_ground;
  const size_t mid = below_feet.size() / 2;
  std::nth_element(below_feet.begin(), below_feet.begin() + static_cast<std::ptrdiff_t>(mid), below_feet.end());
  return spec_.target_ground + below_feet[mid];
}

std::vector<double> Model::target_soles() const {
  const SidePairing& t = spec_.pairing.target;
  return foot_soles(world_track(t.reduced.skeleton, target_pose_motions()), t.feet,
                    engine::up_index(kReducedUp));  // reduced: canonical, Y-up
}

// ---- the steps ----

RootAnchor source_anchor(const ModelFile& m) {
  if (!m.model.grounded_root) return {};
  return {engine::up_index(kReducedUp), m.source_ground, m.source_frame};
}

RootAnchor target_anchor(const ModelFile& m) {
  if (!m.model.grounded_root) return {};
  return {engine::up_index(kReducedUp), m.target_ground, m.target_frame};
}

nn::Tensor to_network_layout(const ClipFeatures& x, int multiple, int min_frames) {
  const int frames = x.frames, cs = x.channels();
  int padded = std::max(frames, min_frames);
  padded = (padded + multiple - 1) / multiple * multiple;
  nn::Tensor input = nn::Tensor::empty(nn::Shape{1, cs, padded});
  for (int c = 0; c < cs; ++c)
    for (int t = 0; t < padded; ++t)
      input.data()[static_cast<size_t>(c) * padded + t] = x.data[static_cast<size_t>(std::min(t, frames - 1)) * cs + c];
  return input;
}

nn::Tensor run_generator(const Generator& g, const nn::Tensor& input, int threads) {
  nn::set_num_threads(threads);
  nn::NoGradGuard no_grad;
  return g.forward(input);
}

ClipFeatures from_network_layout(const nn::Tensor& y, int frames, double fps, const NormStats& stats) {
  ClipFeatures out;
  out.slots = y.dim(1) / kChannelsPerSlot;
  out.frames = frames;
  out.fps = fps;
  const int ct = out.channels(), padded = y.dim(2);
  out.data.resize(static_cast<size_t>(frames) * ct);
  for (int c = 0; c < ct; ++c)
    for (int t = 0; t < frames; ++t) out.data[static_cast<size_t>(t) * ct + c] = y.data()[static_cast<size_t>(c) * padded + t];
  denormalize(stats, &out);
  return out;
}

bool root_from_name(const std::string& name, RootFrom* out) {
  for (const RootFromName& r : kRootFromNames)
    if (name == r.name) return *out = r.root, true;
  return false;
}

std::vector<std::string> root_from_names() {
  std::vector<std::string> names;
  for (const RootFromName& r : kRootFromNames) names.emplace_back(r.name);
  return names;
}

void apply_constraints(const ModelFile& m, const ClipFeatures& raw, ClipFeatures* out, RootFrom root) {
  const int ct = out->channels(), tv = out->velocity_slot(), sv = raw.velocity_slot();
  const double ratio = m.pairing.target_over_source_h();
  const bool frame_level = m.model.variant == Variant::kFrameLevel;
  // Frame-level has no root of its own: even a grounded root's height is the source's, scaled like its
  // velocity. The method keeps its height (its own statistics, §1) and takes the rest as asked.
  const bool copy_root = frame_level || root == RootFrom::kSource;
  const int height = frame_level || !m.model.grounded_root ? -1 : engine::up_index(kReducedUp);
  for (int t = 0; t < out->frames; ++t) {
    float* row = out->data.data() + static_cast<size_t>(t) * ct;
    for (size_t k = 0; k < m.target_constant.joints.size(); ++k)
      for (int c = 0; c < kChannelsPerSlot; ++c)
        row[m.target_constant.joints[k] * kChannelsPerSlot + c] = m.target_constant.values[k][c];
    if (!copy_root) continue;
    for (int c = 0; c < kChannelsPerSlot; ++c) row[c] = raw.at(t, 0, c);
    for (int c = 0; c < 3; ++c)
      if (c != height) row[tv * kChannelsPerSlot + c] = static_cast<float>(raw.at(t, sv, c) * ratio);
  }
}

Result<engine::Motion> target_motion(const ModelFile& m, const ClipFeatures& out, const engine::Motion& source_reduced) {
  engine::Vec3 start = source_reduced.root_translation(0) * m.pairing.target_over_source_h();
  const int up = engine::up_index(kReducedUp);
  start[up] = m.target_root_rest[up];  // used only by the integrated root
  return features_to_motion(m.pairing.target.reduced.skeleton, out, start, target_anchor(m));
}

engine::Motion ground_clip(const ModelFile& m, const engine::Motion& motion, const std::vector<unsigned char>& labels,
                           const std::vector<double>& soles) {
  const SidePairing& t = m.pairing.target;
  const int up = engine::up_index(kReducedUp);
  const PositionTrack track = world_track(t.reduced.skeleton, motion);
  const size_t k = t.feet.size();
  std::vector<double> planted;
  for (int f = 0; f < track.frames; ++f)
    for (size_t i = 0; i < k; ++i)
      if (static_cast<size_t>(f) * k + i < labels.size() && labels[static_cast<size_t>(f) * k + i])
        planted.push_back(track.at(f, t.feet[i])[up] - (i < soles.size() ? soles[i] : 0.0));
  if (planted.empty()) return motion;
  const size_t mid = planted.size() / 2;
  std::nth_element(planted.begin(), planted.begin() + static_cast<std::ptrdiff_t>(mid), planted.end());
  const double offset = m.target_ground - planted[mid];
  engine::MotionDesc d = motion.desc();
  for (int f = 0; f < d.frame_count; ++f) d.local_translations[static_cast<size_t>(f) * d.joint_count][up] += offset;
  auto built = engine::Motion::build(std::move(d), t.reduced.skeleton, "grounding");
  return built ? *built : motion;  // a finite offset on a valid motion cannot fail
}

engine::Clip expand_to_file(const ModelFile& m, const engine::Motion& target_reduced, const engine::Clip& source) {
  engine::Clip clip;
  clip.source = source.source;
  clip.name = source.name.empty() ? "retargeted" : source.name + " (retargeted)";
  clip.skeleton = m.target_skeleton;
  clip.motion = expand_to_original(m.pairing.target.reduced, m.target_skeleton, target_reduced);
  clip.up = m.pairing.target.up;
  return clip;
}

// ---- the pipeline ----

Result<RetargetDetail> Model::retarget_detailed(const engine::Clip& clip, RetargetOptions options) const {
  const ModelFile& m = spec_;
  if (auto st = check_same_skeleton(m.source_skeleton, clip, "the model's source skeleton"); !st) return st;
  if (auto st = check_finite(clip); !st) return st;
  if (auto st = check_resampled_length(clip, m.train.fps); !st) return st;
  if (clip.motion.frame_count() < 1)
    return Status::error(format_error(clip_label(clip), 0, "no frames to retarget", "at least 1", "0"));
  if (clip.motion.frame_count() == 1) {
    // A single pose (a reference or rest pose file) is retargeted as that pose held still for one
    // training window, and the result's first frame is the answer: the networks and the losses
    // work on motion, and a held pose is the motion a pose stands for.
    // Held at the model's own rate (not the file's frame time, which a one-frame file barely states).
    engine::Clip held = clip;
    const double frame_time = 1.0 / m.train.fps;
    held.motion = frames_of_first(clip.motion, clip.skeleton, std::max(2, m.train.window), frame_time);
    auto d = retarget_detailed(held, options);
    if (!d) return d.status();
    d->source_reduced = frames_of_first(d->source_reduced, m.pairing.source.reduced.skeleton, 1, frame_time);
    d->target_reduced = frames_of_first(d->target_reduced, m.pairing.target.reduced.skeleton, 1, frame_time);
    d->clip.motion = frames_of_first(d->clip.motion, d->clip.skeleton, 1, d->clip.motion.frame_time_s());
    return d;
  }
  RetargetDetail out;
  // A clip in another up axis or unit than the training source's is first brought into its frame.
  const engine::Motion in_frame = to_side_frame(m.pairing.source, clip.skeleton, clip.motion, clip.up);
  out.source_reduced = reduce_and_resample(m.pairing.source.reduced, m.source_skeleton, in_frame, m.train.fps);
  const ClipFeatures raw =
      motion_features(m.pairing.source.reduced.skeleton, out.source_reduced, m.train.fps, true, source_anchor(m));
  ClipFeatures x = raw;
  normalize(m.source_stats, &x);
  // Fully convolutional: any length the strided layers divide, at least one training window.
  int multiple = 1;
  if (m.model.temporal_scaling)
    for (int l = 0; l < m.model.layers; ++l) multiple *= m.model.encoder_stride;
  const nn::Tensor input = to_network_layout(x, multiple, m.train.window);
  const nn::Tensor y = run_generator(*net_->g, input, threads_);
  ClipFeatures features = from_network_layout(y, x.frames, m.train.fps, m.target_stats);
  apply_constraints(m, raw, &features, options.root);
  auto motion = target_motion(m, features, out.source_reduced);
  if (!motion) return Status::error(format_error(clip_label(clip), 0, "retarget failed: " + motion.message()));
  out.target_reduced = std::move(*motion);
  const std::vector<double> soles = options.cleanup ? target_soles() : std::vector<double>{};
  if (options.cleanup) {
    const auto labels = engine::foot_contacts(m.pairing.source.reduced.skeleton, out.source_reduced, m.pairing.source.feet,
                                              m.pairing.source.height, m.train.contact_epsilon, m.train.fps);
    out.target_reduced = ground_clip(m, out.target_reduced, labels, soles);
  }
  out.clip = expand_to_file(m, out.target_reduced, clip);
  if (options.cleanup) {
    // 7. Foot lock (after step 6, the expansion), on the file's skeleton (its legs and IK work on the joints the file has).
    const double floor = target_floor();
    auto locked = lock_retargeted_feet(m.pairing, out.source_reduced, m.train.fps, m.train.contact_epsilon,
                                       m.target_skeleton, out.clip.motion, {m.target_ground, floor, soles});
    if (!locked) return Status::error(format_error(clip_label(clip), 0, locked.message()));
    // 8. Ground clearance: what the foot lock does not hold (a tail, a head) lifted above the ground.
    GroundClearanceInput clear;
    clear.skeleton = &m.target_skeleton;
    clear.motion = &*locked;
    clear.feet = m.pairing.target.file_feet();
    clear.up = m.pairing.target.up;
    clear.ground_height = floor;
    auto cleared = clear_ground(clear);
    if (!cleared) return Status::error(format_error(clip_label(clip), 0, cleared.message()));
    out.clip.motion = std::move(*cleared);
    out.target_reduced = reduce_motion(m.pairing.target.reduced, m.target_skeleton, out.clip.motion);
  }
  return out;
}

Result<engine::Clip> Model::retarget(const engine::Clip& clip, RetargetOptions options) const {
  auto d = retarget_detailed(clip, options);
  if (!d) return d.status();
  return std::move(d->clip);
}

}  // namespace p2m::retarget
