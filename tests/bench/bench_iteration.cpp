// p2m-bench iteration: one full training iteration (G step, pose D and motion D steps with gradient
// penalties) on the configuration of shared/bench/p2m_reference.py: dog -> T.rex, batch 16, window 64.
#if P2M_RETARGET_AVAILABLE
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "retarget/iteration.h"
#include "retarget/nn/autograd.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/precision.h"
#include "tests/bench/bench.h"
#include "tests/reference_skeletons.h"

namespace {

using namespace p2m;
using namespace p2m::retarget;

// The reference's skeletons; the last entry of each is the velocity node.
using p2m::test::kDogParents;
using p2m::test::kTrexParents;

nn::Tensor randn(const nn::Shape& s, nn::Rng& rng, float scale = 1.0f) {
  nn::Tensor t = nn::Tensor::empty(s);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = scale * rng.normal();
  return t;
}

DomainInfo domain(const std::vector<int>& parents_with_velocity, std::vector<int> ee, nn::Rng& rng) {
  DomainInfo d;
  d.skeleton.parents.assign(parents_with_velocity.begin(), parents_with_velocity.end() - 1);
  const int j = static_cast<int>(d.skeleton.parents.size());
  for (int k = 0; k < 3 * j; ++k) d.skeleton.offsets.push_back(10.0f * rng.normal());
  d.skeleton.end_effectors = std::move(ee);
  const int c = (j + 1) * 6;
  d.mean = nn::Tensor::zeros(nn::Shape{c});
  d.std = nn::Tensor::ones(nn::Shape{c});
  d.chain_lengths = chain_lengths(d.skeleton);
  d.reference_positions = rest_positions(d.skeleton);
  return d;
}

P2M_BENCH_HELP("iteration",
               "Measures one full training iteration of the method (generator step, pose critic and motion\n"
               "critic steps with gradient penalties) on the configuration of ../shared/bench/p2m_reference.py:\n"
               "dog -> T.rex skeletons, random inputs, --batch 16, --window 64 frames, --threads 2 compute\n"
               "threads; --iters 10 timed iterations after one warm-up.\n"
               "--config default: our training default (D_M also trains G); reference: the released code's\n"
               "choices, the same work as the PyTorch reference. --profile 1 adds a per-op table and the\n"
               "wall time split into the compute pool's parallel regions and serial code (stderr).\n"
               "--precision auto|fp32|bf16: the convolutions' and critics' products (auto: bf16 where the CPU\n"
               "has AVX-512 BF16; the default is fp32, the configuration measured before issue 15).\n"
               "Prints ms_per_iter (wall), cpu_ms_per_iter (process CPU, all threads) and parameter counts.\n"
               "Peer: tests/bench/compare_iteration.sh runs the PyTorch reference and this alternately and\n"
               "prints the ratios.");

int run(const std::vector<std::string>& args) {
  int threads = 2, batch = 16, iters = 10, window = 64;
  bool profile = false;
  nn::MatmulPrecision precision = nn::MatmulPrecision::kFp32;
  TrainConfig train;
  for (size_t i = 0; i + 1 < args.size(); i += 2) {
    const int v = std::atoi(args[i + 1].c_str());
    if (args[i] == "--profile") {
      profile = v != 0;
    } else if (args[i] == "--config") {
      if (args[i + 1] == "reference") {
        // What shared/bench/p2m_reference.py computes: the released code's choices (no D_M term in
        // the G step, one alpha per batch and the joint-axis norm in the penalty).
        train.motion_adversarial_for_g = false;
        train.gradient_penalty_form = GradientPenaltyForm::kReleased;
      } else if (args[i + 1] != "default") {
        std::fprintf(stderr, "p2m-bench iteration: --config expects reference or default, got '%s'\n", args[i + 1].c_str());
        return 2;
      }
    } else if (args[i] == "--precision") {
      if (!nn::parse_precision(args[i + 1], &precision)) {
        std::fprintf(stderr, "p2m-bench iteration: --precision expects auto, fp32 or bf16, got '%s'\n", args[i + 1].c_str());
        return 2;
      }
    } else if (args[i] == "--threads") threads = v;
    else if (args[i] == "--batch") batch = v;
    else if (args[i] == "--iters") iters = v;
    else if (args[i] == "--window") window = v;
    else {
      std::fprintf(stderr, "p2m-bench iteration: unknown option '%s'\n", args[i].c_str());
      return 2;
    }
  }
  if (threads < 1 || batch < 1 || iters < 1 || window < 16 || window % 4) {
    std::fprintf(stderr, "p2m-bench iteration: expected --threads/--batch/--iters >= 1 and --window a multiple of 4 >= 16\n");
    return 2;
  }
  nn::set_num_threads(threads);
  std::string error;
  if (!nn::resolve_precision(precision, &precision, &error)) {
    std::fprintf(stderr, "p2m-bench iteration: %s\n", error.c_str());
    return 2;
  }
  const nn::PrecisionGuard products(precision);
  nn::Rng rng(24);
  auto built = Networks::build(kDogParents, kTrexParents, ModelConfig{}, train, rng);
  if (!built) {
    std::fprintf(stderr, "p2m-bench iteration: %s\n", built.message().c_str());
    return 1;
  }
  Networks& net = **built;
  Batch b;
  b.source_info = domain(kDogParents, {19, 23, 5, 10, 15}, rng);
  b.target_info = domain(kTrexParents, {19, 23, 7, 11, 15}, rng);
  b.feet = {0, 1};
  b.source = randn(nn::Shape{batch, static_cast<int>(kDogParents.size()) * 6, window}, rng);
  b.target_poses = randn(nn::Shape{batch, static_cast<int>(kTrexParents.size()) * 6, window}, rng);
  b.source_contacts = nn::Tensor::empty(nn::Shape{batch, window, 2});
  for (int64_t i = 0; i < b.source_contacts.numel(); ++i) b.source_contacts.data()[i] = rng.uniform() < 0.5f ? 1.0f : 0.0f;
  HistoryPool pool(net.train.history_size, net.train.history_probability);
  train_iteration(net, b, pool, rng);  // warm-up: scratch buffers, thread pool
  nn::set_op_profiling(profile);
  nn::set_pool_timing(profile);
  const double t0 = bench::now_s(), c0 = bench::cpu_s();
  float sink = 0;
  for (int i = 0; i < iters; ++i) sink += train_iteration(net, b, pool, rng).generator_total;
  const double ms = (bench::now_s() - t0) * 1000.0 / iters;
  const double cpu_ms = (bench::cpu_s() - c0) * 1000.0 / iters;
  std::printf("{\"ms_per_iter\": %.2f, \"cpu_ms_per_iter\": %.2f, \"batch\": %d, \"window\": %d, \"threads\": %d, \"params_g\": %lld, "
              "\"params_dpose\": %lld, \"params_dmotion\": %lld, \"precision\": \"%s\", \"finite\": %s}\n",
              ms, cpu_ms, batch, window, threads, static_cast<long long>(net.generator_params.size()),
              static_cast<long long>(net.pose_params.size()), static_cast<long long>(net.motion_params.size()),
              nn::precision_name(precision), sink == sink ? "true" : "false");
  if (profile) {
    const nn::PoolTiming pt = nn::pool_timing();
    nn::set_pool_timing(false);
    nn::set_op_profiling(false);
    // Wall time per iteration split into the pool's parallel regions and the serial rest.
    const double region_ms = pt.region_s * 1000.0 / iters;
    std::fprintf(stderr,
                 "pool (ms per iteration): %.0f parallel regions %.2f (the caller waiting at their ends %.2f, workers busy "
                 "%.2f), serial %.2f of %.2f wall\n",
                 double(pt.jobs) / iters, region_ms, pt.caller_wait_s * 1000.0 / iters, pt.worker_busy_s * 1000.0 / iters,
                 ms - region_ms, ms);
    std::fprintf(stderr, "%-28s %8s %10s %8s %10s   (ms per iteration)\n", "op", "fwd n", "fwd ms", "bwd n", "bwd ms");
    for (const nn::OpProfile& p : nn::op_profile())
      std::fprintf(stderr, "%-28s %8.1f %10.2f %8.1f %10.2f\n", p.name, double(p.forward_calls) / iters,
                   p.forward_ms / iters, double(p.backward_calls) / iters, p.backward_ms / iters);
  }
  return 0;
}

P2M_BENCH("iteration", "[--threads 2] [--batch 16] [--iters 10] [--window 64] [--config default|reference] [--precision fp32|bf16|auto] [--profile 1]  one training iteration, dog -> T.rex", run);

}  // namespace
#endif
