// Inference with a trained model, apart from training: what the model file describes (skeletons,
// pairing, statistics, grounds) and the generator, and retarget() as the named steps it runs. The
// Trainer owns one Model and trains its networks; the CLI and the studio retarget through it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/clip.h"
#include "engine/motion.h"
#include "engine/status.h"
#include "retarget/features.h"
#include "retarget/iteration.h"
#include "retarget/model_file.h"
#include "retarget/nn/tensor.h"

namespace p2m::retarget {

// What a retarget does after the network (the network's own output is the rest).
// Where a retarget's root orientation and horizontal travel come from (docs/method.md §7). The root
// height is the network's either way (with the grounded root: a height above the target's ground).
enum class RootFrom {
  kSource,   // the source's, as frame-level does: turned and travelling as the source, scaled by h_T / h_S
  kNetwork,  // G's own root (the paper's): on held-out clips it strays (the Fox faced >45 deg off 57 % of D1_ex03)
};

// RootFrom's names, as `--root` spells them: the one list the parser and the command lines read.
struct RootFromName {
  RootFrom root;
  const char* name;
};
inline constexpr RootFromName kRootFromNames[] = {{RootFrom::kSource, "source"}, {RootFrom::kNetwork, "network"}};

// One of kRootFromNames; false (and *out untouched) for anything else.
bool root_from_name(const std::string& name, RootFrom* out);
std::vector<std::string> root_from_names();

struct RetargetOptions {
  bool cleanup = true;  // grounding and the foot lock (off: the raw network output, e.g. to compare)
  RootFrom root = RootFrom::kSource;
};

// A retarget with its intermediate motions: the source on its reduced skeleton at the training rate, the
// network's output on the target's reduced skeleton, and what is written (the target's file skeleton).
struct RetargetDetail {
  engine::Motion source_reduced;
  engine::Motion target_reduced;
  engine::Clip clip;
};

class Model {
 public:
  // Networks for `spec` (its configuration and reduced skeletons), initialised from its seed; weights
  // stored in `spec` (generator, pose, motion) are restored into them and then cleared from the spec.
  static Result<Model> build(ModelFile spec, const std::string& where);
  // A model file: checks magic, version, checksum; the training state (history, pools) stays in spec().
  static Result<Model> load(const std::string& path);

  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  // Retargets a clip of the source skeleton (any length; a single frame is retargeted as that pose
  // held still, and comes back as one frame) into a clip of the target's.
  Result<engine::Clip> retarget(const engine::Clip& source_clip, RetargetOptions options = {}) const;
  Result<RetargetDetail> retarget_detailed(const engine::Clip& source_clip, RetargetOptions options = {}) const;

  const ModelFile& spec() const { return spec_; }
  ModelFile& spec() { return spec_; }  // the trainer fills statistics and records progress here
  Networks& networks() { return *net_; }
  const Networks& networks() const { return *net_; }
  int threads() const { return threads_; }
  void set_threads(int threads);  // 0: all cores

  const Pairing& pairing() const { return spec_.pairing; }
  const engine::Skeleton& source_skeleton() const { return spec_.source_skeleton; }
  const engine::Skeleton& target_skeleton() const { return spec_.target_skeleton; }
  double target_ground() const { return spec_.target_ground; }
  // How low a joint of the target may go: target_ground, lowered by how far its own poses put their lowest
  // joint (of those not below a foot) under their lowest foot, median over the pose frames, on its file
  // skeleton. An elephant's toe joints sit 0.06 H under the toe ends its feet are; most creatures' floor is
  // their ground. The ground clearance, the foot lock's body floor and body_penetration use it.
  double target_floor() const;
  // How far above target_ground each target foot (pairing().target.feet order) stands when planted in its
  // own poses (foot_soles over the pose set, reduced skeleton): the foot lock pins it there, eval measures
  // it from there. The Fox's wrists: 0.05 H; pinned at the ground, its front legs were pushed into it.
  std::vector<double> target_soles() const;
  // The target's training poses on its reduced skeleton (one motion per pose source).
  std::vector<engine::Motion> target_pose_motions() const;

 private:
  Model(ModelFile spec, std::unique_ptr<Networks> net, int threads);
  ModelFile spec_;
  std::unique_ptr<Networks> net_;
  int threads_ = 1;
};

// Weights and Adam state of one ParamStore <-> their stored form (restore checks names and shapes).
StoredParams store_params(const nn::ParamStore& store, const nn::Adam& adam);
Status restore_params(nn::ParamStore& store, nn::Adam& adam, const StoredParams& stored, const std::string& file,
                      const char* what);

// ---- the steps of Model::retarget, in order; each stands alone (and has its own test) ----

// The anchors of both sides' velocity slots (none when the model integrates the root's height).
RootAnchor source_anchor(const ModelFile& spec);
RootAnchor target_anchor(const ModelFile& spec);

// 1. To network layout: normalized features as a [1, C, T'] tensor, padded in time by repeating the last
// frame to at least `min_frames` and a multiple of `multiple` (what the strided layers divide).
nn::Tensor to_network_layout(const ClipFeatures& normalized, int multiple, int min_frames);

// 2. G: the generator's forward pass without a graph, on `threads` compute threads.
nn::Tensor run_generator(const Generator& g, const nn::Tensor& input, int threads);

// The way back from the network: the first `frames` frames of [1, C, T'] as un-normalized features.
ClipFeatures from_network_layout(const nn::Tensor& y, int frames, double fps, const NormStats& stats);

// 3. Constraints: joints that never move in the target's poses take their constant value; the
// frame-level baseline's root copies the source's rotation and its scaled velocity (docs/method.md §9).
void apply_constraints(const ModelFile& spec, const ClipFeatures& source_raw, ClipFeatures* out,
                       RootFrom root = RootFrom::kSource);

// 4. Features to motion on the target's reduced skeleton: the horizontal path starts at the source's
// first root position scaled by h_T / h_S; the height comes from the ground (or, integrated, from the
// poses' mean root height).
Result<engine::Motion> target_motion(const ModelFile& spec, const ClipFeatures& out,
                                     const engine::Motion& source_reduced);

// 5. Grounding: the whole clip moved up or down by one offset so that the target's feet, on the frames
// where the source's feet are planted, stand on the target's ground (foot k at target_ground + soles[k],
// Model::target_soles; empty: 0) at their median (a constant offset; no frame's shape changes). `labels`
// are the source's foot contacts (frame * feet + k).
engine::Motion ground_clip(const ModelFile& spec, const engine::Motion& target_reduced,
                           const std::vector<unsigned char>& labels, const std::vector<double>& soles = {});

// 6. Expand to the file's skeleton: the reduced motion written on the target's own joints. With cleanup
// the foot lock (foot_lock_retarget.h, step 7) then runs on that motion: its legs and IK are the file's
// joints; and then the ground clearance (ground_clearance.h, step 8) lifts what hangs free (a tail, a head).
engine::Clip expand_to_file(const ModelFile& spec, const engine::Motion& target_reduced, const engine::Clip& source);

}  // namespace p2m::retarget
