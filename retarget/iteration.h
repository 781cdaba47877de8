// One training iteration of the asymmetric CycleGAN (docs/method.md §4-5): the networks with their
// three optimisers, the batch layout they expect, and one G step followed by the D steps.
#pragma once

#include <iterator>
#include <memory>
#include <vector>

#include "engine/status.h"
#include "retarget/config.h"
#include "retarget/history_pool.h"
#include "retarget/losses.h"
#include "retarget/networks.h"
#include "retarget/nn/params.h"
#include "retarget/nn/rng.h"

namespace p2m::retarget {

// What train_iteration reads. Channels are slot-major: slot s owns channels [6 s, 6 s + 6); slot 0 is
// the root orientation (6D), slots 1..J-1 the other joints, slot J the root velocity [vx vy vz 0 0 0].
struct Batch {
  nn::Tensor source;           // [B, (J_S + 1) * 6, T] normalized source windows
  nn::Tensor target_poses;     // [B, (J_T + 1) * 6, T] normalized target poses (velocity slot zero)
  nn::Tensor source_contacts;  // [B, T, F] source foot contact labels in {0, 1}, F = feet.size()
  DomainInfo source_info;      // statistics to denormalize, offsets, end-effectors, h, rest positions
  DomainInfo target_info;      // the same for the target; end-effectors paired with the source's by index
  std::vector<int> feet;       // which entries of the end-effector lists are feet (contact loss)
};

// G = Enc_S + Dec_T, F = Enc_T + Dec_S, AE = Enc_S + Dec_S (shared with G and F), D_P, D_M, and Adam
// for {G, F}, D_P and D_M. Parameters live in three ParamStores (enumerable for checkpoints).
struct Networks {
  // `*_parents` include the velocity node as the last joint (see topology.h); `*_chain_continues` are the
  // pairing's TopologyOptions::chain_continues of each side.
  static Result<std::unique_ptr<Networks>> build(const std::vector<int>& source_parents,
                                                 const std::vector<int>& target_parents, const ModelConfig& model,
                                                 const TrainConfig& train, nn::Rng& rng,
                                                 const std::vector<int>& source_chain_continues = {},
                                                 const std::vector<int>& target_chain_continues = {});
  Networks(const Networks&) = delete;
  Networks& operator=(const Networks&) = delete;

  ModelConfig model;
  TrainConfig train;
  TopologyPlan source_plan, target_plan;
  nn::ParamStore generator_params, pose_params, motion_params;
  std::shared_ptr<Encoder> enc_s, enc_t;
  std::shared_ptr<Decoder> dec_s, dec_t;
  std::unique_ptr<Generator> g, f, ae;
  std::unique_ptr<PoseDiscriminator> d_pose;
  std::unique_ptr<MotionDiscriminator> d_motion;
  std::unique_ptr<nn::Adam> opt_generators, opt_pose, opt_motion;

 private:
  Networks() = default;
};

// Every term of one iteration, unweighted except the totals.
struct IterationLosses {
  float adversarial_pose = 0, adversarial_motion = 0, cycle = 0, auto_encoding = 0;
  float ee_offset = 0, ee_velocity = 0, contact = 0, generator_total = 0;
  float ground_contact = 0, penetration = 0;  // the grounded root's terms (ModelConfig::grounded_root)
  float critic_pose = 0, penalty_pose = 0, discriminator_pose_total = 0;
  float critic_motion = 0, penalty_motion = 0, discriminator_motion_total = 0;
  float root = 0;  // the root's orientation and travel against the source's (root_loss)
};

// One step's losses as the run's history keeps them.
struct LossRecord {
  int step = 0;
  IterationLosses losses;
};

// The one list of loss terms: the model file stores them in this order (changing it changes
// the file format), the CLI prints and the studio plots them from it.
struct LossTerm {
  float IterationLosses::*field;
  const char* name;      // the field's name
  const char* label;     // the studio's legend
  const char* progress;  // the CLI progress line's tag; nullptr: not printed there
  int digits;            // decimals on the progress line
  bool plotted;          // shown by default in the studio's plot
  uint32_t since = 1;    // the first model file version that stores it (older files read 0)
};
inline constexpr LossTerm kLossTerms[] = {
    {&IterationLosses::adversarial_pose, "adversarial_pose", "adv pose", "advP", 3, false},
    {&IterationLosses::adversarial_motion, "adversarial_motion", "adv motion", "advM", 3, false},
    {&IterationLosses::cycle, "cycle", "cycle", "cyc", 4, true},
    {&IterationLosses::auto_encoding, "auto_encoding", "auto-enc", "ae", 4, false},
    {&IterationLosses::ee_offset, "ee_offset", "ee offset", "ee", 4, false},
    {&IterationLosses::ee_velocity, "ee_velocity", "ee velocity", "vel", 5, true},
    {&IterationLosses::contact, "contact", "contact", "con", 4, true},
    {&IterationLosses::generator_total, "generator_total", "G total", "G", 4, true},
    {&IterationLosses::critic_pose, "critic_pose", "critic pose", nullptr, 4, false},
    {&IterationLosses::penalty_pose, "penalty_pose", "GP pose", nullptr, 4, false},
    {&IterationLosses::discriminator_pose_total, "discriminator_pose_total", "D pose", "D_P", 4, true},
    {&IterationLosses::critic_motion, "critic_motion", "critic motion", nullptr, 4, false},
    {&IterationLosses::penalty_motion, "penalty_motion", "GP motion", nullptr, 4, false},
    {&IterationLosses::discriminator_motion_total, "discriminator_motion_total", "D motion", "D_M", 4, true},
    {&IterationLosses::ground_contact, "ground_contact", "ground contact", "gnd", 4, false},
    {&IterationLosses::penetration, "penetration", "penetration", "pen", 4, false},
    {&IterationLosses::root, "root", "root", "root", 4, false, 3},
};
inline constexpr int kLossTermCount = static_cast<int>(std::size(kLossTerms));
static_assert(sizeof(IterationLosses) == sizeof(float) * std::size(kLossTerms),
              "every float of IterationLosses has its row in kLossTerms");

// One G step (all generator losses, one Adam step of G and F), then the pose and motion D steps
// (critic loss + gradient penalty each, on fakes through the history pool). Deterministic for a given
// Rng state and nn::num_threads().
IterationLosses train_iteration(Networks& net, const Batch& batch, HistoryPool& pool, nn::Rng& rng);

}  // namespace p2m::retarget
