// Every hyperparameter of the asymmetric CycleGAN (docs/method.md §4-6) with its default, and the
// choices docs/method.md §9 lists as decisions, as settings. One place, so a model file can record what it used.
#pragma once

#include <iterator>
#include <string>
#include <string_view>

#include "retarget/topology.h"

namespace p2m::retarget {

// The method and the baselines of docs/method.md §9, built from the same code.
enum class Variant {
  kP2m,         // the full method
  kFrameLevel,  // per-frame CycleGAN: kernel 1, no temporal scaling, no motion D, no contact loss
  kNoGan,       // the full method without the adversarial terms (no pose prior)
};

// The variants' names, as the command line, the studio, its settings and `p2m eval` spell them:
// one row per Variant, in the enum's order (checked below).
struct VariantName {
  Variant variant;
  const char* name;
};
inline constexpr VariantName kVariantNames[] = {
    {Variant::kP2m, "p2m"}, {Variant::kFrameLevel, "frame-level"}, {Variant::kNoGan, "no-gan"}};
inline constexpr int kVariantCount = static_cast<int>(std::size(kVariantNames));
constexpr bool variant_rows_in_order() {
  for (int i = 0; i < kVariantCount; ++i)
    if (static_cast<int>(kVariantNames[i].variant) != i) return false;
  return true;
}
static_assert(variant_rows_in_order(), "kVariantNames lists every Variant once, in the enum's order");

inline const char* variant_name(Variant v) { return kVariantNames[static_cast<int>(v)].name; }
inline bool variant_from_name(std::string_view name, Variant* out) {
  for (const VariantName& v : kVariantNames)
    if (name == v.name) return *out = v.variant, true;
  return false;
}
// "p2m, frame-level or no-gan" with the defaults; "p2m|frame-level|no-gan" with ("|", "|").
inline std::string variant_choices(const char* separator = ", ", const char* last_separator = " or ") {
  std::string s;
  for (int i = 0; i < kVariantCount; ++i)
    s += std::string(i == 0 ? "" : i + 1 == kVariantCount ? last_separator : separator) + kVariantNames[i].name;
  return s;
}

// How the WGAN-GP interpolates and measures the critic's gradient (a decision, docs/method.md §9).
enum class GradientPenaltyForm {
  kPerSample,  // alpha per sample, norm over the whole sample (the usual WGAN-GP; default)
  kReleased,   // one alpha per batch, norm along the joint axis only (the authors' released code)
};
// How many values the enum has (the model file checks stored values against it); keep kReleased last.
inline constexpr int kGradientPenaltyFormCount = static_cast<int>(GradientPenaltyForm::kReleased) + 1;

// How the optimisers' learning rate moves over a run (docs/method.md §3).
enum class LearningRateSchedule {
  kConstant,     // the paper's: the same rate every step
  kLinearDecay,  // from the rate at the first step down to zero at the end of the run's budget
};
inline constexpr int kLearningRateScheduleCount = static_cast<int>(LearningRateSchedule::kLinearDecay) + 1;
// The schedules' names, as `p2m train --learning-rate-schedule` spells them, in the enum's order.
inline constexpr const char* kLearningRateScheduleNames[] = {"constant", "linear"};
static_assert(std::size(kLearningRateScheduleNames) == kLearningRateScheduleCount, "one name per schedule");
inline const char* learning_rate_schedule_name(LearningRateSchedule s) { return kLearningRateScheduleNames[static_cast<int>(s)]; }
inline bool learning_rate_schedule_from_name(std::string_view name, LearningRateSchedule* out) {
  for (int i = 0; i < kLearningRateScheduleCount; ++i)
    if (name == kLearningRateScheduleNames[i]) return *out = static_cast<LearningRateSchedule>(i), true;
  return false;
}

struct ModelConfig {
  Variant variant = Variant::kP2m;
  GlobalNeighbourhood global_neighbourhood = GlobalNeighbourhood::kFixed;  // a decision (§9)
  int layers = 2;                 // encoder layers (the last one pools whole chains)
  int neighbour_distance = 2;     // N(i) = { j : edge distance <= 2 }
  int input_channels = 6;         // per slot: 6D rotation, or the padded root velocity
  int kernel_size = 15;           // odd; reflect padding (K - 1) / 2
  int encoder_stride = 2;         // decoders upsample by the same factor (linear x2)
  bool temporal_scaling = true;   // false: stride 1 and no upsampling (frame-level)
  float leaky_slope = 0.2f;
  float residual_scale = 0.1f;    // root and velocity slots: residual_scale * net + input
  // The velocity slot's up channel holds the root's height above the ground (absolute, with the
  // target's own statistics from its poses) instead of the integrated vertical velocity of the original method (docs/method.md §1), and
  // the ground losses hold planted feet on it. false: the method as written (it sinks and drifts).
  bool grounded_root = true;
  // Pose discriminator (per frame, on the non-root non-velocity joints).
  int pose_joint_features = 64;   // shared per-joint feature 6 -> 64 -> 64
  int pose_whole_hidden = 128;    // whole-pose MLP 64 * J_d -> 128 -> 128 -> 1
  float pose_head_scale = 10.0f;  // output per joint = 10 * head_j + whole
  float pose_head_init_std = 0.05f;
  int motion_last_channels = 1;   // motion D = Encoder_S with 1 channel per slot at its last conv

  // The frame-level baseline runs the same networks per frame.
  static ModelConfig for_variant(Variant v) {
    ModelConfig c;
    c.variant = v;
    if (v == Variant::kFrameLevel) {
      c.kernel_size = 1;
      c.temporal_scaling = false;
    }
    return c;
  }
};

struct LossWeights {
  float adversarial_pose = 0.1f;
  float adversarial_motion = 0.1f;
  float cycle = 1.0f;
  float auto_encoding = 0.1f;
  float ee_offset = 5.0f;
  float ee_velocity = 100.0f;
  float contact = 5.0f;
  float ground_contact = 5.0f;  // |foot height above the ground| / h where the source foot is in contact
  float penetration = 5.0f;     // depth of a foot below the ground / h, every frame
  float root = 2.0f;            // the root's orientation and travel against the source's (ours, docs/method.md §5)
  float gradient_penalty = 0.1f;
  float critic_scale = 0.5f;  // D loss = 0.5 * (mean D(fake) - mean D(real)) + GP
};

// Every weight of LossWeights by the name `p2m train --loss-weight NAME=VALUE` takes (the loss
// terms' names of kLossTerms, iteration.h, where a term has one); a static_assert keeps it whole.
struct LossWeightName {
  const char* name;
  float LossWeights::*field;
};
inline constexpr LossWeightName kLossWeightNames[] = {
    {"adversarial_pose", &LossWeights::adversarial_pose},
    {"adversarial_motion", &LossWeights::adversarial_motion},
    {"cycle", &LossWeights::cycle},
    {"auto_encoding", &LossWeights::auto_encoding},
    {"ee_offset", &LossWeights::ee_offset},
    {"ee_velocity", &LossWeights::ee_velocity},
    {"contact", &LossWeights::contact},
    {"ground_contact", &LossWeights::ground_contact},
    {"penetration", &LossWeights::penetration},
    {"root", &LossWeights::root},
    {"gradient_penalty", &LossWeights::gradient_penalty},
    {"critic_scale", &LossWeights::critic_scale},
};
static_assert(sizeof(LossWeights) == sizeof(float) * std::size(kLossWeightNames),
              "every weight of LossWeights has its name in kLossWeightNames");

struct TrainConfig {
  LossWeights weights;
  // The paper's equation trains G against D_M; the released code gives G no gradient from D_M (§9).
  bool motion_adversarial_for_g = true;
  GradientPenaltyForm gradient_penalty_form = GradientPenaltyForm::kPerSample;
  float gradient_penalty_eps = 1e-12f;  // inside the norm's sqrt: finite gradient at 0
  float learning_rate = 1e-4f;  // the rate of the first step; LearningRateSchedule says what follows
  LearningRateSchedule learning_rate_schedule = LearningRateSchedule::kConstant;
  int schedule_steps = 0;  // kLinearDecay: the run's budget, the step count at which the rate reaches zero
  float adam_beta1 = 0.5f;
  float adam_beta2 = 0.999f;
  float adam_eps = 1e-8f;
  int batch_size = 16;        // the paper uses 128; CPU default smaller
  int window = 64;            // frames per window (T)
  int history_size = 20;      // generated windows kept for the D step (CycleGAN image pool)
  float history_probability = 0.5f;
  float fps = 30.0f;          // the source is resampled to this rate
  float contact_epsilon = 0.003f;  // contact when |e_t - e_{t-1}| / H < eps per frame
  int threads = 0;            // 0: all cores
  unsigned long long seed = 1;
};

inline bool uses_gan(Variant v) { return v != Variant::kNoGan; }
inline bool uses_motion(Variant v) { return v != Variant::kFrameLevel; }  // motion D, contact, velocity

}  // namespace p2m::retarget
