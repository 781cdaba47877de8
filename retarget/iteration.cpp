// Networks construction and the training iteration, top to bottom: G step, pose D step, motion D step.
#include "retarget/iteration.h"

#include "engine/check.h"
#include "retarget/nn/autograd.h"
#include "retarget/nn/ops.h"

namespace p2m::retarget {
namespace {

// Freezing the critics during the G step skips their weight gradients (they would be zeroed anyway).
void set_trainable(nn::ParamStore& store, bool on) {
  for (const nn::Tensor& p : store.params()) nn::Tensor(p).set_requires_grad(on);
}

// A critic's scores of real and fake batches from one pass over both (samples are scored independently):
// half the calls, and one weight-gradient product per layer instead of two.
template <class Critic>
std::pair<nn::Tensor, nn::Tensor> score_both(const Critic& d, const nn::Tensor& real, const nn::Tensor& fake) {
  const int b = real.dim(0);
  nn::Tensor both = d.forward(nn::concat({real, fake}, 0));
  return {nn::slice(both, 0, 0, b), nn::slice(both, 0, b, b + fake.dim(0))};
}

struct CriticLosses {
  float critic = 0, penalty = 0, total = 0;
};

// One critic step: WGAN critic loss on real against (pooled) fake plus the gradient penalty on
// their interpolates, then one Adam step of that critic's parameters.
template <class Critic>
CriticLosses critic_step(const Critic& d, const nn::Tensor& real, const nn::Tensor& fake, PenaltyUnit unit,
                         const TrainConfig& train, nn::ParamStore& params, nn::Adam& opt, nn::Rng& rng) {
  auto [real_score, fake_score] = score_both(d, real, fake);
  nn::Tensor critic = critic_loss(real_score, fake_score, train.weights.critic_scale);
  nn::Tensor penalty = gradient_penalty([&d](const nn::Tensor& v) { return d.forward(v); }, real, fake,
                                        train.gradient_penalty_form, unit, rng, train.gradient_penalty_eps);
  nn::Tensor loss = nn::add(critic, nn::mul_scalar(penalty, train.weights.gradient_penalty));
  CriticLosses out{critic.item(), penalty.item(), loss.item()};
  params.zero_grad();
  loss.backward();
  opt.step();
  return out;
}

nn::AdamOptions adam_options(const TrainConfig& t) {
  nn::AdamOptions o;
  o.lr = t.learning_rate;
  o.beta1 = t.adam_beta1;
  o.beta2 = t.adam_beta2;
  o.eps = t.adam_eps;
  return o;
}

}  // namespace

Result<std::unique_ptr<Networks>> Networks::build(const std::vector<int>& source_parents,
                                                  const std::vector<int>& target_parents, const ModelConfig& model,
                                                  const TrainConfig& train, nn::Rng& rng,
                                                  const std::vector<int>& source_chain_continues,
                                                  const std::vector<int>& target_chain_continues) {
  TopologyOptions options;
  options.global = model.global_neighbourhood;
  options.layers = model.layers;
  options.max_distance = model.neighbour_distance;
  options.chain_continues = source_chain_continues;
  auto sp = plan_topology(source_parents, options);
  if (!sp) return sp.status();
  options.chain_continues = target_chain_continues;
  auto tp = plan_topology(target_parents, options);
  if (!tp) return tp.status();
  if (sp->final_slots != tp->final_slots)
    return Status::error(format_error("networks", 0, "source and target skeletons pool to different primal skeletons",
                                      std::to_string(sp->final_slots) + " slots on both sides",
                                      std::to_string(tp->final_slots) + " target slots"));
  std::unique_ptr<Networks> n(new Networks());
  n->model = model;
  n->train = train;
  n->source_plan = *sp;
  n->target_plan = *tp;
  n->enc_s = std::make_shared<Encoder>(n->generator_params, "enc_s", n->source_plan, model, rng);
  n->dec_t = std::make_shared<Decoder>(n->generator_params, "dec_t", n->target_plan, model, rng);
  n->enc_t = std::make_shared<Encoder>(n->generator_params, "enc_t", n->target_plan, model, rng);
  n->dec_s = std::make_shared<Decoder>(n->generator_params, "dec_s", n->source_plan, model, rng);
  n->g = std::make_unique<Generator>(n->enc_s, n->dec_t, model.residual_scale);
  n->f = std::make_unique<Generator>(n->enc_t, n->dec_s, model.residual_scale);
  n->ae = std::make_unique<Generator>(n->enc_s, n->dec_s, model.residual_scale);
  n->d_pose = std::make_unique<PoseDiscriminator>(n->pose_params, "d_pose", n->target_plan.layers[0].in_slots, model, rng);
  n->d_motion = std::make_unique<MotionDiscriminator>(n->motion_params, "d_motion", n->source_plan, model, rng);
  n->opt_generators = std::make_unique<nn::Adam>(n->generator_params, adam_options(train));
  n->opt_pose = std::make_unique<nn::Adam>(n->pose_params, adam_options(train));
  n->opt_motion = std::make_unique<nn::Adam>(n->motion_params, adam_options(train));
  return n;
}

IterationLosses train_iteration(Networks& net, const Batch& batch, HistoryPool& pool, nn::Rng& rng) {
  const LossWeights& w = net.train.weights;
  const bool gan = uses_gan(net.model.variant), motion = uses_motion(net.model.variant);
  IterationLosses out;
  const nn::Tensor& x = batch.source;

  // ---- G step ----
  set_trainable(net.pose_params, false);
  set_trainable(net.motion_params, false);
  // AE = Enc_S + Dec_S shares G's encoder and F's decoder (Networks::build): one encoding of x serves G and
  // AE (same values, half the encoder work), and one decoder pass over both latents serves F and AE.
  P2M_CHECK(&net.ae->encoder() == &net.g->encoder(), "train_iteration: AE must share G's encoder");
  nn::Tensor z = net.g->encoder().forward(x);
  nn::Tensor y = net.g->decode(z, x);
  const auto [x_cycle, x_auto] = decode_together(*net.f, net.f->encoder().forward(y), y, *net.ae, z, x);
  EndEffectorPositions ee_s;
  {
    nn::NoGradGuard constant;  // the source side is data
    ee_s = end_effector_positions(denormalize(x, batch.source_info.mean, batch.source_info.std),
                                  batch.source_info.skeleton);
  }
  EndEffectorPositions ee_t = end_effector_positions(denormalize(y, batch.target_info.mean, batch.target_info.std),
                                                     batch.target_info.skeleton);
  nn::Tensor cycle = l1_loss(x_cycle, x);
  nn::Tensor autoenc = l1_loss(x_auto, x);
  nn::Tensor offset = ee_offset_loss(ee_t.root_frame, batch.target_info, ee_s.root_frame, batch.source_info);
  nn::Tensor total = nn::add(nn::mul_scalar(cycle, w.cycle), nn::mul_scalar(autoenc, w.auto_encoding));
  total = nn::add(total, nn::mul_scalar(offset, w.ee_offset));
  if (w.root > 0) {
    nn::Tensor root = root_loss(y, x, batch.target_info.skeleton.up_axis);
    total = nn::add(total, nn::mul_scalar(root, w.root));
    out.root = root.item();
  }
  out.cycle = cycle.item();
  out.auto_encoding = autoenc.item();
  out.ee_offset = offset.item();
  if (motion) {
    nn::Tensor velocity = ee_velocity_loss(ee_t.global, batch.target_info, ee_s.global, batch.source_info);
    nn::Tensor contact = contact_loss(ee_t.global, batch.target_info, batch.source_contacts, batch.feet);
    total = nn::add(total, nn::add(nn::mul_scalar(velocity, w.ee_velocity), nn::mul_scalar(contact, w.contact)));
    out.ee_velocity = velocity.item();
    out.contact = contact.item();
  }
  if (motion && batch.target_info.skeleton.up_axis >= 0) {
    // The grounded root: planted feet on the target's ground, no foot under it. Not for frame-level,
    // which copies the source's root and has no contact terms (docs/method.md §9).
    nn::Tensor planted = ground_contact_loss(ee_t.global, batch.target_info, batch.source_contacts, batch.feet);
    nn::Tensor under = penetration_loss(ee_t.global, batch.target_info, batch.feet);
    total = nn::add(total, nn::add(nn::mul_scalar(planted, w.ground_contact), nn::mul_scalar(under, w.penetration)));
    out.ground_contact = planted.item();
    out.penetration = under.item();
  }
  if (gan) {
    nn::Tensor adv_pose = nn::neg(nn::mean(net.d_pose->forward(y)));
    total = nn::add(total, nn::mul_scalar(adv_pose, w.adversarial_pose));
    out.adversarial_pose = adv_pose.item();
    if (motion && net.train.motion_adversarial_for_g) {
      nn::Tensor adv_motion = nn::neg(nn::mean(net.d_motion->forward(x_cycle)));
      total = nn::add(total, nn::mul_scalar(adv_motion, w.adversarial_motion));
      out.adversarial_motion = adv_motion.item();
    }
  }
  out.generator_total = total.item();
  net.generator_params.zero_grad();
  total.backward();
  net.opt_generators->step();
  set_trainable(net.pose_params, true);
  set_trainable(net.motion_params, true);
  if (!gan) return out;

  // ---- pose D step: target poses against generated ones ----
  const nn::Tensor fake_poses = pool.pose.query(y.detach(), rng);
  const CriticLosses pose = critic_step(*net.d_pose, batch.target_poses, fake_poses, PenaltyUnit::kFrame, net.train,
                                        net.pose_params, *net.opt_pose, rng);
  out.critic_pose = pose.critic;
  out.penalty_pose = pose.penalty;
  out.discriminator_pose_total = pose.total;
  if (!motion) return out;

  // ---- motion D step: source windows against cycled ones ----
  const nn::Tensor fake_windows = pool.motion.query(x_cycle.detach(), rng);
  const CriticLosses mot = critic_step(*net.d_motion, x, fake_windows, PenaltyUnit::kWindow, net.train,
                                       net.motion_params, *net.opt_motion, rng);
  out.critic_motion = mot.critic;
  out.penalty_motion = mot.penalty;
  out.discriminator_motion_total = mot.total;
  return out;
}

}  // namespace p2m::retarget
