// One training iteration of the asymmetric CycleGAN (METHOD.md sections 3-4): the networks with their
// three optimisers, the batch layout they expect, and one G step followed by the D steps.
#pragma once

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
  nn::Tensor source;           // [B, (J_S + 1) * 6, T] normalised source windows
  nn::Tensor target_poses;     // [B, (J_T + 1) * 6, T] normalised target poses (velocity slot zero)
  nn::Tensor source_contacts;  // [B, T, F] source foot contact labels in {0, 1}, F = feet.size()
  DomainInfo source_info;      // statistics to denormalise, offsets, end-effectors, h, rest positions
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
};

// One step's losses as the run's history keeps them.
struct LossRecord {
  int step = 0;
  IterationLosses losses;
};

// One G step (all generator losses, one Adam step of G and F), then the pose and motion D steps
// (critic loss + gradient penalty each, on fakes through the history pool). Deterministic for a given
// Rng state and nn::num_threads().
IterationLosses train_iteration(Networks& net, const Batch& batch, HistoryPool& pool, nn::Rng& rng);

}  // namespace p2m::retarget
