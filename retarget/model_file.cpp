// Encoding and decoding of the .p2m model file, section by section; every count is checked against the
// bytes left and every index against its range before anything is built.
#include "retarget/model_file.h"

#include "engine/atomic_file.h"
#include "engine/side_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace p2m::retarget {
namespace {

// Enum counts for the range checks of stored values, each taken from its enum (or its list).
constexpr uint32_t kRoleCount = std::size(engine::kAllRoles);
constexpr uint32_t kUpAxisCount = static_cast<uint32_t>(engine::UpAxis::Z) + 1;  // Y, Z

constexpr uint64_t kMaxModelBytes = uint64_t(1) << 32;
constexpr size_t kHeaderBytes = 8 + 4 + 8;  // magic, version, total size

uint64_t fnv1a(const uint8_t* p, size_t n) {
  uint64_t h = 1469598103934665603ULL;
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

class Writer {
 public:
  std::vector<uint8_t> out;
  template <class T>
  void pod(T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
  }
  void u8(bool v) { pod<uint8_t>(v ? 1 : 0); }
  void u32(uint32_t v) { pod(v); }
  void i32(int v) { pod<int32_t>(v); }
  void f32(float v) { pod(v); }
  void f64(double v) { pod(v); }
  void count(size_t n) { u32(static_cast<uint32_t>(n)); }
  void str(const std::string& s) {
    count(s.size());
    out.insert(out.end(), s.begin(), s.end());
  }
  void strs(const std::vector<std::string>& v) {
    count(v.size());
    for (const auto& s : v) str(s);
  }
  void ints(const std::vector<int>& v) {
    count(v.size());
    for (int x : v) i32(x);
  }
  void floats(const std::vector<float>& v) {
    count(v.size());
    const uint8_t* b = reinterpret_cast<const uint8_t*>(v.data());
    out.insert(out.end(), b, b + sizeof(float) * v.size());
  }
  void doubles(const std::vector<double>& v) {
    count(v.size());
    for (double x : v) f64(x);
  }
  void vec3(engine::Vec3 v) {
    f64(v.x);
    f64(v.y);
    f64(v.z);
  }
};

// Reads with bounds checks; the first failure is kept and every later read returns zeros.
class Reader {
 public:
  Reader(const std::vector<uint8_t>& buf, size_t begin, size_t end, std::string name)
      : buf_(buf), pos_(begin), end_(end), name_(std::move(name)) {}
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  void section(const char* s) { section_ = s; }
  void fail(const std::string& what, const std::string& expected = {}, const std::string& found = {}) {
    if (error_.empty()) error_ = format_error(name_, 0, what + " (" + section_ + ")", expected, found);
  }
  template <class T>
  T pod() {
    T v{};
    if (!ok()) return v;
    if (end_ - pos_ < sizeof(T)) {
      fail("file ends early (truncated)");
      return v;
    }
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  bool u8() {
    const uint8_t v = pod<uint8_t>();
    if (v > 1) fail("invalid flag", "0 or 1", std::to_string(v));
    return v == 1;
  }
  uint32_t u32() { return pod<uint32_t>(); }
  int i32() { return pod<int32_t>(); }
  int i32_in(int lo, int hi, const char* what) {
    const int v = i32();
    if (ok() && (v < lo || v > hi))
      fail(std::string(what) + " out of range", "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
           std::to_string(v));
    return v;
  }
  uint32_t enum_below(uint32_t n, const char* what) {
    const uint32_t v = u32();
    if (ok() && v >= n) fail(std::string("unknown ") + what, "a value below " + std::to_string(n), std::to_string(v));
    return v;
  }
  float f32() { return pod<float>(); }
  float finite_f32(const char* what) {
    const float v = f32();
    if (ok() && !std::isfinite(v)) fail(std::string(what) + " is not finite", "a finite number", "NaN or Inf");
    return v;
  }
  double f64() { return pod<double>(); }
  // An element count that the remaining bytes can hold at `min_bytes` per element.
  size_t count(size_t min_bytes) {
    const uint32_t n = u32();
    if (!ok()) return 0;
    if (static_cast<uint64_t>(n) * std::max<size_t>(min_bytes, 1) > end_ - pos_) {
      fail("file ends early (truncated)", std::to_string(n) + " entries", std::to_string(end_ - pos_) + " bytes left");
      return 0;
    }
    return n;
  }
  std::string str() {
    const size_t n = count(1);
    if (!ok()) return {};
    std::string s(reinterpret_cast<const char*>(buf_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::vector<std::string> strs() {
    std::vector<std::string> v(count(4));
    for (auto& s : v) s = str();
    return v;
  }
  std::vector<int> ints() {
    std::vector<int> v(count(4));
    for (int& x : v) x = i32();
    return v;
  }
  std::vector<float> floats() {
    std::vector<float> v(count(4));
    if (!v.empty()) {
      std::memcpy(v.data(), buf_.data() + pos_, sizeof(float) * v.size());
      pos_ += sizeof(float) * v.size();
    }
    return v;
  }
  std::vector<double> doubles() {
    std::vector<double> v(count(8));
    for (double& x : v) x = f64();
    return v;
  }
  engine::Vec3 vec3() {
    engine::Vec3 v;
    v.x = f64();
    v.y = f64();
    v.z = f64();
    return v;
  }
  size_t left() const { return end_ - pos_; }

 private:
  const std::vector<uint8_t>& buf_;
  size_t pos_, end_;
  std::string name_, section_ = "header", error_;
};

// ---- sections ----

void put_model_config(Writer& w, const ModelConfig& c) {
  w.u32(static_cast<uint32_t>(c.variant));
  w.u32(static_cast<uint32_t>(c.global_neighbourhood));
  for (int v : {c.layers, c.neighbour_distance, c.input_channels, c.kernel_size, c.encoder_stride}) w.i32(v);
  w.u8(c.temporal_scaling);
  w.f32(c.leaky_slope);
  w.f32(c.residual_scale);
  w.i32(c.pose_joint_features);
  w.i32(c.pose_whole_hidden);
  w.f32(c.pose_head_scale);
  w.f32(c.pose_head_init_std);
  w.i32(c.motion_last_channels);
  w.u8(c.grounded_root);
}

ModelConfig get_model_config(Reader& r) {
  r.section("model config");
  ModelConfig c;
  c.variant = static_cast<Variant>(r.enum_below(kVariantCount, "variant"));
  c.global_neighbourhood = static_cast<GlobalNeighbourhood>(r.enum_below(kGlobalNeighbourhoodCount, "global neighbourhood"));
  c.layers = r.i32_in(1, 8, "layers");
  c.neighbour_distance = r.i32_in(0, 64, "neighbour distance");
  c.input_channels = r.i32_in(1, 64, "input channels");
  c.kernel_size = r.i32_in(1, 63, "kernel size");
  c.encoder_stride = r.i32_in(1, 8, "encoder stride");
  c.temporal_scaling = r.u8();
  c.leaky_slope = r.finite_f32("leaky slope");
  c.residual_scale = r.finite_f32("residual scale");
  c.pose_joint_features = r.i32_in(1, 4096, "pose joint features");
  c.pose_whole_hidden = r.i32_in(1, 4096, "pose whole hidden");
  c.pose_head_scale = r.finite_f32("pose head scale");
  c.pose_head_init_std = r.finite_f32("pose head init std");
  c.motion_last_channels = r.i32_in(0, 4096, "motion last channels");
  c.grounded_root = r.u8();
  return c;
}

void put_train_config(Writer& w, const TrainConfig& t) {
  const LossWeights& x = t.weights;
  for (float v : {x.adversarial_pose, x.adversarial_motion, x.cycle, x.auto_encoding, x.ee_offset, x.ee_velocity,
                  x.contact, x.ground_contact, x.penetration, x.gradient_penalty, x.critic_scale, x.root})
    w.f32(v);
  w.u8(t.motion_adversarial_for_g);
  w.u32(static_cast<uint32_t>(t.gradient_penalty_form));
  for (float v : {t.gradient_penalty_eps, t.learning_rate, t.adam_beta1, t.adam_beta2, t.adam_eps}) w.f32(v);
  w.i32(t.batch_size);
  w.i32(t.window);
  w.i32(t.history_size);
  w.f32(t.history_probability);
  w.f32(t.fps);
  w.f32(t.contact_epsilon);
  w.i32(t.threads);
  w.pod<uint64_t>(t.seed);
  w.u32(static_cast<uint32_t>(t.learning_rate_schedule));
  w.i32(t.schedule_steps);
}

TrainConfig get_train_config(Reader& r, uint32_t version) {
  r.section("train config");
  TrainConfig t;
  LossWeights& x = t.weights;
  for (float* v : {&x.adversarial_pose, &x.adversarial_motion, &x.cycle, &x.auto_encoding, &x.ee_offset,
                   &x.ee_velocity, &x.contact, &x.ground_contact, &x.penetration, &x.gradient_penalty,
                   &x.critic_scale})
    *v = r.finite_f32("loss weight");
  x.root = version >= 3 ? r.finite_f32("loss weight") : 0.0f;
  t.motion_adversarial_for_g = r.u8();
  t.gradient_penalty_form = static_cast<GradientPenaltyForm>(r.enum_below(kGradientPenaltyFormCount, "gradient penalty form"));
  for (float* v : {&t.gradient_penalty_eps, &t.learning_rate, &t.adam_beta1, &t.adam_beta2, &t.adam_eps})
    *v = r.finite_f32("optimiser setting");
  t.batch_size = r.i32_in(1, 1 << 16, "batch size");
  t.window = r.i32_in(1, 1 << 16, "window");
  t.history_size = r.i32_in(0, 1 << 16, "history size");
  t.history_probability = r.finite_f32("history probability");
  t.fps = r.finite_f32("fps");
  if (r.ok() && !(t.fps > 0)) r.fail("fps out of range", "a positive rate", std::to_string(t.fps));
  t.contact_epsilon = r.finite_f32("contact epsilon");
  t.threads = r.i32_in(0, 1024, "threads");
  t.seed = r.pod<uint64_t>();
  if (version >= 4) {  // before, every run kept its rate constant
    t.learning_rate_schedule =
        static_cast<LearningRateSchedule>(r.enum_below(kLearningRateScheduleCount, "learning rate schedule"));
    t.schedule_steps = r.i32_in(0, 100000000, "schedule steps");
    if (r.ok() && t.learning_rate_schedule == LearningRateSchedule::kLinearDecay && t.schedule_steps < 1)
      r.fail("schedule steps out of range", "the budget of a decaying rate, >= 1", std::to_string(t.schedule_steps));
  }
  return t;
}

void put_side_options(Writer& w, const SideOptions& s) {
  w.strs(s.drop_joints);
  w.count(s.ee_map.size());
  for (const auto& [role, joint] : s.ee_map) {
    w.u32(static_cast<uint32_t>(role));
    w.str(joint);
  }
}

SideOptions get_side_options(Reader& r) {
  SideOptions s;
  s.drop_joints = r.strs();
  s.ee_map.resize(r.count(8));
  for (auto& [role, joint] : s.ee_map) {
    role = static_cast<Role>(r.enum_below(kRoleCount, "role"));
    joint = r.str();
  }
  return s;
}

void put_skeleton(Writer& w, const engine::Skeleton& sk) {
  const engine::SkeletonDesc& d = sk.desc();
  w.strs(d.names);
  w.ints(d.parents);
  w.count(d.rest_offsets.size());
  for (const auto& v : d.rest_offsets) w.vec3(v);
  w.count(d.rest_rotations.size());
  for (const auto& q : d.rest_rotations) {
    w.f64(q.w);
    w.f64(q.x);
    w.f64(q.y);
    w.f64(q.z);
  }
  w.count(d.channels.size());
  for (const auto& ch : d.channels) {
    w.count(ch.size());
    for (engine::Channel c : ch) w.pod<uint8_t>(static_cast<uint8_t>(c));
  }
  w.count(d.end_site.size());
  for (bool b : d.end_site) w.u8(b);
}

engine::Skeleton get_skeleton(Reader& r, const std::string& file, const char* what) {
  engine::SkeletonDesc d;
  d.names = r.strs();
  d.parents = r.ints();
  d.rest_offsets.resize(r.count(24));
  for (auto& v : d.rest_offsets) v = r.vec3();
  d.rest_rotations.resize(r.count(32));
  for (auto& q : d.rest_rotations) {
    q.w = r.f64();
    q.x = r.f64();
    q.y = r.f64();
    q.z = r.f64();
  }
  d.channels.resize(r.count(4));
  for (auto& ch : d.channels) {
    ch.resize(r.count(1));
    for (auto& c : ch) {
      const uint8_t v = r.pod<uint8_t>();
      if (v >= engine::kChannelCount)
        r.fail("unknown channel", "0.." + std::to_string(engine::kChannelCount - 1), std::to_string(v));
      c = static_cast<engine::Channel>(v);
    }
  }
  d.end_site.resize(r.count(1));
  for (size_t i = 0; i < d.end_site.size(); ++i) d.end_site[i] = r.u8();
  if (!r.ok()) return {};
  auto built = engine::Skeleton::build(std::move(d), file);
  if (!built) {
    r.fail(std::string("invalid ") + what + ": " + built.message());
    return {};
  }
  return *built;
}

void put_side(Writer& w, const SidePairing& s) {
  w.str(s.source);
  put_skeleton(w, s.reduced.skeleton);
  w.ints(s.reduced.original_of);
  w.ints(s.reduced.reduced_of);
  w.ints(s.reduced.chain_continues);
  w.u32(static_cast<uint32_t>(s.up));
  w.count(s.chains.size());
  for (const RoleChain& c : s.chains) {
    w.u32(static_cast<uint32_t>(c.role));
    w.ints(c.joints);
  }
  w.ints(s.end_effectors);
  w.ints(s.feet);
  w.doubles(s.chain_lengths);
  w.f64(s.height);
  w.f64(s.leg_length);
  w.strs(s.dropped);
}

void check_indices(Reader& r, const std::vector<int>& v, int lo, int n, const char* what) {
  for (int x : v)
    if (x < lo || x >= n) {
      r.fail(std::string(what) + " index out of range", "[" + std::to_string(lo) + ", " + std::to_string(n) + ")",
             std::to_string(x));
      return;
    }
}

SidePairing get_side(Reader& r, const std::string& file, int original_joints) {
  SidePairing s;
  s.source = r.str();
  s.reduced.skeleton = get_skeleton(r, file, "reduced skeleton");
  const int n = s.reduced.skeleton.joint_count();
  s.reduced.original_of = r.ints();
  s.reduced.reduced_of = r.ints();
  s.reduced.chain_continues = r.ints();
  s.up = static_cast<engine::UpAxis>(r.enum_below(kUpAxisCount, "up axis"));
  s.reduced.file_up = s.up;  // the reduced skeleton's canonical frame follows from the file's
  s.chains.resize(r.count(8));
  for (RoleChain& c : s.chains) {
    c.role = static_cast<Role>(r.enum_below(kRoleCount, "role"));
    c.joints = r.ints();
    check_indices(r, c.joints, 0, n, "chain joint");
  }
  s.end_effectors = r.ints();
  s.feet = r.ints();
  s.chain_lengths = r.doubles();
  s.height = r.f64();
  s.leg_length = r.f64();
  s.dropped = r.strs();
  if (!r.ok()) return s;
  if (static_cast<int>(s.reduced.original_of.size()) != n)
    r.fail("reduced joint map size differs", std::to_string(n), std::to_string(s.reduced.original_of.size()));
  if (static_cast<int>(s.reduced.reduced_of.size()) != original_joints)
    r.fail("original joint map size differs", std::to_string(original_joints),
           std::to_string(s.reduced.reduced_of.size()));
  check_indices(r, s.reduced.original_of, 0, original_joints, "original joint");
  check_indices(r, s.reduced.reduced_of, -1, n, "reduced joint");
  check_indices(r, s.reduced.chain_continues, 0, n, "chain continuation");
  check_indices(r, s.end_effectors, 0, n, "end-effector");
  check_indices(r, s.feet, 0, n, "foot");
  if (s.chain_lengths.size() != s.end_effectors.size())
    r.fail("chain length count differs", std::to_string(s.end_effectors.size()), std::to_string(s.chain_lengths.size()));
  if (!(s.height > 0) || !(s.leg_length > 0) || !std::isfinite(s.height) || !std::isfinite(s.leg_length))
    r.fail("height or leg length is not positive", "positive finite numbers",
           std::to_string(s.height) + ", " + std::to_string(s.leg_length));
  return s;
}

void put_roles(Writer& w, const std::vector<Role>& v) {
  w.count(v.size());
  for (Role x : v) w.u32(static_cast<uint32_t>(x));
}

std::vector<Role> get_roles(Reader& r) {
  std::vector<Role> v(r.count(4));
  for (Role& x : v) x = static_cast<Role>(r.enum_below(kRoleCount, "role"));
  return v;
}

void put_stats(Writer& w, const NormStats& s) {
  w.floats(s.mean);
  w.floats(s.std);
}

NormStats get_stats(Reader& r, int slots, const char* what) {
  NormStats s;
  s.mean = r.floats();
  s.std = r.floats();
  const size_t c = static_cast<size_t>(slots) * kChannelsPerSlot;
  if (r.ok() && (s.mean.size() != c || s.std.size() != c))
    r.fail(std::string(what) + " statistics size differs", std::to_string(c) + " channels",
           std::to_string(s.mean.size()) + " and " + std::to_string(s.std.size()));
  for (size_t i = 0; r.ok() && i < s.mean.size(); ++i)
    if (!std::isfinite(s.mean[i]) || !std::isfinite(s.std[i]) || !(s.std[i] > 0))
      r.fail(std::string(what) + " statistics are not finite and positive", "finite mean, std > 0",
             "channel " + std::to_string(i));
  return s;
}

void put_params(Writer& w, const StoredParams& p) {
  w.strs(p.names);
  w.count(p.shapes.size());
  for (const auto& s : p.shapes) w.ints(s);
  w.floats(p.values);
  w.pod<int64_t>(p.adam_steps);
  w.floats(p.adam_m);
  w.floats(p.adam_v);
}

StoredParams get_params(Reader& r, const char* what) {
  r.section(what);
  StoredParams p;
  p.names = r.strs();
  p.shapes.resize(r.count(4));
  for (auto& s : p.shapes) s = r.ints();
  p.values = r.floats();
  p.adam_steps = r.pod<int64_t>();
  p.adam_m = r.floats();
  p.adam_v = r.floats();
  if (!r.ok()) return p;
  if (p.names.size() != p.shapes.size())
    r.fail("parameter names and shapes differ in count", std::to_string(p.names.size()), std::to_string(p.shapes.size()));
  size_t total = 0;
  for (const auto& s : p.shapes) {
    size_t n = 1;
    for (int d : s) n *= static_cast<size_t>(std::max(d, 0));
    total += n;
  }
  if (total != p.values.size()) r.fail("parameter values differ from the shapes", std::to_string(total), std::to_string(p.values.size()));
  if (!p.adam_m.empty() && (p.adam_m.size() != total || p.adam_v.size() != total))
    r.fail("optimiser state size differs", std::to_string(total), std::to_string(p.adam_m.size()));
  if (p.adam_steps < 0) r.fail("negative optimiser step count", ">= 0", std::to_string(p.adam_steps));
  for (size_t i = 0; r.ok() && i < p.values.size(); ++i)
    if (!std::isfinite(p.values[i])) r.fail("a weight is not finite", "finite weights", "NaN or Inf at " + std::to_string(i));
  return p;
}

void put_features(Writer& w, const ClipFeatures& f) {
  w.i32(f.slots);
  w.i32(f.frames);
  w.f64(f.fps);
  w.floats(f.data);
}

ClipFeatures get_features(Reader& r, int slots) {
  ClipFeatures f;
  f.slots = r.i32();
  f.frames = r.i32();
  f.fps = r.f64();
  f.data = r.floats();
  if (r.ok() && (f.slots != slots || f.frames < 0 ||
                 static_cast<size_t>(f.frames) * static_cast<size_t>(f.channels()) != f.data.size() || !(f.fps > 0)))
    r.fail("target pose block is inconsistent", std::to_string(slots) + " slots",
           std::to_string(f.slots) + " slots, " + std::to_string(f.frames) + " frames");
  return f;
}

void put_pool(Writer& w, const std::vector<std::vector<float>>& pool) {
  w.count(pool.size());
  for (const auto& v : pool) w.floats(v);
}

std::vector<std::vector<float>> get_pool(Reader& r) {
  std::vector<std::vector<float>> pool(r.count(4));
  for (auto& v : pool) v = r.floats();
  return pool;
}

}  // namespace

std::vector<uint8_t> encode_model(const ModelFile& m) {
  Writer w;
  w.out.insert(w.out.end(), kModelMagic, kModelMagic + 8);
  w.u32(kModelVersion);
  w.pod<uint64_t>(0);  // total size, patched below
  put_model_config(w, m.model);
  put_train_config(w, m.train);
  put_side_options(w, m.pairing_options.source);
  put_side_options(w, m.pairing_options.target);
  put_skeleton(w, m.source_skeleton);
  put_skeleton(w, m.target_skeleton);
  put_side(w, m.pairing.source);
  put_side(w, m.pairing.target);
  put_roles(w, m.pairing.ee_roles);
  put_roles(w, m.pairing.foot_roles);
  w.i32(m.pairing.final_slots);
  w.str(m.pairing.description);
  put_stats(w, m.source_stats);
  put_stats(w, m.target_stats);
  w.ints(m.target_constant.joints);
  for (const auto& v : m.target_constant.values)
    for (float x : v) w.f32(x);
  w.count(m.target_poses.size());
  for (const auto& f : m.target_poses) put_features(w, f);
  w.vec3(m.target_root_rest);
  w.f64(m.source_ground);
  w.f64(m.target_ground);
  for (const engine::Quat& q : {m.source_frame, m.target_frame})
    for (double v : {q.w, q.x, q.y, q.z}) w.f64(v);
  put_params(w, m.generator);
  put_params(w, m.pose);
  put_params(w, m.motion);
  w.i32(m.step);
  w.count(m.history.size());
  for (const LossRecord& rec : m.history) {
    w.i32(rec.step);
    for (const LossTerm& term : kLossTerms) w.f32(rec.losses.*term.field);
  }
  put_pool(w, m.pool_pose);
  put_pool(w, m.pool_motion);
  const uint64_t total = w.out.size() + 8;
  std::memcpy(w.out.data() + 12, &total, 8);
  w.pod<uint64_t>(fnv1a(w.out.data(), w.out.size()));
  return w.out;
}

Result<ModelFile> decode_model(const std::vector<uint8_t>& buf, const std::string& name) {
  auto err = [&](const std::string& what, const std::string& expected = {}, const std::string& found = {}) {
    return Status::error(format_error(name, 0, what, expected, found));
  };
  if (buf.size() < 8 || std::memcmp(buf.data(), kModelMagic, 8) != 0)
    return err("not a p2m model file", "the magic P2M\\0MODL",
               buf.size() < 8 ? std::to_string(buf.size()) + " bytes" : "other bytes");
  if (buf.size() < kHeaderBytes + 8)
    return err("file ends early (truncated)", "at least " + std::to_string(kHeaderBytes + 8) + " bytes",
               std::to_string(buf.size()));
  uint32_t version = 0;
  uint64_t total = 0, stored_sum = 0;
  std::memcpy(&version, buf.data() + 8, 4);
  std::memcpy(&total, buf.data() + 12, 8);
  const std::string readable = kOldestModelVersion == kModelVersion
                                   ? "version " + std::to_string(kModelVersion)
                                   : "versions " + std::to_string(kOldestModelVersion) + ".." + std::to_string(kModelVersion);
  if (version > kModelVersion)
    return err("model file version " + std::to_string(version) +
                   " is newer than this build reads: open it with the p2m that wrote it, or train the model again "
                   "with this one (p2m train)",
               readable, "version " + std::to_string(version));
  if (version < kOldestModelVersion)
    return err("model file version " + std::to_string(version) +
                   " is older than this build reads: train the model again (p2m train), or open it with an older p2m",
               readable, "version " + std::to_string(version));
  if (buf.size() < total)
    return err("file ends early (truncated)", std::to_string(total) + " bytes", std::to_string(buf.size()));
  if (buf.size() > total)
    return err("file is longer than its header says", std::to_string(total) + " bytes", std::to_string(buf.size()));
  std::memcpy(&stored_sum, buf.data() + buf.size() - 8, 8);
  const uint64_t actual = fnv1a(buf.data(), buf.size() - 8);
  if (stored_sum != actual) {
    char e[40], f[40];
    std::snprintf(e, sizeof e, "0x%016llx", static_cast<unsigned long long>(stored_sum));
    std::snprintf(f, sizeof f, "0x%016llx", static_cast<unsigned long long>(actual));
    return err("checksum mismatch (corrupt file)", e, f);
  }

  Reader r(buf, kHeaderBytes, buf.size() - 8, name);
  ModelFile m;
  m.model = get_model_config(r);
  m.train = get_train_config(r, version);
  r.section("pairing options");
  m.pairing_options.source = get_side_options(r);
  m.pairing_options.target = get_side_options(r);
  r.section("source skeleton");
  m.source_skeleton = get_skeleton(r, name, "source skeleton");
  r.section("target skeleton");
  m.target_skeleton = get_skeleton(r, name, "target skeleton");
  r.section("source pairing");
  m.pairing.source = get_side(r, name, m.source_skeleton.joint_count());
  r.section("target pairing");
  m.pairing.target = get_side(r, name, m.target_skeleton.joint_count());
  r.section("pairing");
  m.pairing.ee_roles = get_roles(r);
  m.pairing.foot_roles = get_roles(r);
  m.pairing.final_slots = r.i32();
  m.pairing.description = r.str();
  if (r.ok() && (m.pairing.source.end_effectors.size() != m.pairing.ee_roles.size() ||
                 m.pairing.target.end_effectors.size() != m.pairing.ee_roles.size() ||
                 m.pairing.source.feet.size() != m.pairing.foot_roles.size() ||
                 m.pairing.target.feet.size() != m.pairing.foot_roles.size()))
    r.fail("end-effector or foot counts differ between the sides");
  const int src_slots = m.pairing.source.reduced.skeleton.joint_count() + 1;
  const int dst_slots = m.pairing.target.reduced.skeleton.joint_count() + 1;
  r.section("statistics");
  m.source_stats = get_stats(r, src_slots, "source");
  m.target_stats = get_stats(r, dst_slots, "target");
  r.section("constant joints");
  m.target_constant.joints = r.ints();
  check_indices(r, m.target_constant.joints, 0, dst_slots - 1, "constant joint");
  m.target_constant.values.resize(m.target_constant.joints.size());
  for (auto& v : m.target_constant.values)
    for (float& x : v) x = r.finite_f32("constant joint value");
  r.section("target poses");
  m.target_poses.resize(r.count(16));
  for (auto& f : m.target_poses) f = get_features(r, dst_slots);
  m.target_root_rest = r.vec3();
  m.source_ground = r.f64();
  m.target_ground = r.f64();
  for (engine::Quat* q : {&m.source_frame, &m.target_frame}) {
    for (double* v : {&q->w, &q->x, &q->y, &q->z}) *v = r.f64();
    if (!engine::is_finite(*q) || std::fabs(engine::dot(*q, *q) - 1.0) > 1e-6) r.fail("body frame is not a unit quaternion");
  }
  if (!std::isfinite(m.source_ground) || !std::isfinite(m.target_ground)) r.fail("ground height is not finite");
  m.generator = get_params(r, "generator weights");
  m.pose = get_params(r, "pose discriminator weights");
  m.motion = get_params(r, "motion discriminator weights");
  r.section("progress");
  m.step = r.i32_in(0, 1 << 30, "step count");
  size_t stored_terms = 0;
  for (const LossTerm& term : kLossTerms) stored_terms += term.since <= version;
  m.history.resize(r.count(4 + 4 * stored_terms));
  for (LossRecord& rec : m.history) {
    rec.step = r.i32();
    for (const LossTerm& term : kLossTerms)
      if (term.since <= version) rec.losses.*term.field = r.f32();
  }
  r.section("history pool");
  m.pool_pose = get_pool(r);
  m.pool_motion = get_pool(r);
  if (r.ok() && r.left() != 0) r.fail("unexpected bytes after the last section", "0", std::to_string(r.left()));
  if (!r.ok()) return Status::error(r.error());
  return m;
}

Status write_model_file(const std::string& path, const ModelFile& file) {
  const std::vector<uint8_t> bytes = encode_model(file);
  return engine::write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Result<ModelFile> read_model_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return Status::error(format_error(path, 0, "cannot open the model file"));
  const std::streamoff len = f.tellg();
  if (len < 0 || static_cast<uint64_t>(len) > kMaxModelBytes)
    return Status::error(format_error(path, 0, "model file size out of range",
                                      "at most " + std::to_string(kMaxModelBytes) + " bytes", std::to_string(len)));
  std::vector<uint8_t> buf(static_cast<size_t>(len));
  f.seekg(0);
  if (len > 0) f.read(reinterpret_cast<char*>(buf.data()), len);
  if (!f) return Status::error(format_error(path, 0, "read failed"));
  return decode_model(buf, path);
}

}  // namespace p2m::retarget
