// p2m-bench layer: one skeleton convolution (dog skeleton, 28 slots, 6 -> 12 channels per slot, K = 15,
// stride 2, reflect padding 7) forward + backward of square().mean() w.r.t. weight, bias and input:
// the configuration of `p2m_reference.py --layer`.
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "tests/bench/bench.h"

#ifdef P2M_NN_AVAILABLE
#include "retarget/nn/autograd.h"
#include "retarget/nn/block_conv.h"
#include "retarget/nn/init.h"
#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"
#include "retarget/nn/precision.h"
#include "tests/reference_skeletons.h"

namespace p2m::bench {
namespace {

using p2m::test::kDogParents;

// Edge neighbourhoods within distance 2, plus the global slot, by the reference's own rule (the global
// slot reads edge 0's neighbourhood and those edges read it).
std::vector<std::vector<int>> dog_neighbourhoods() {
  std::vector<std::pair<int, int>> edges;
  for (size_t i = 1; i < kDogParents.size(); ++i) edges.push_back({kDogParents[i], static_cast<int>(i)});
  int e = static_cast<int>(edges.size());
  const int kInf = 1 << 20;
  std::vector<std::vector<int>> d(e, std::vector<int>(e, kInf));
  for (int i = 0; i < e; ++i)
    for (int j = 0; j < e; ++j) {
      bool share = edges[i].first == edges[j].first || edges[i].first == edges[j].second ||
                   edges[i].second == edges[j].first || edges[i].second == edges[j].second;
      d[i][j] = i == j ? 0 : (share ? 1 : kInf);
    }
  for (int k = 0; k < e; ++k)
    for (int i = 0; i < e; ++i)
      for (int j = 0; j < e; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
  std::vector<std::vector<int>> nb(e);
  for (int i = 0; i < e; ++i)
    for (int j = 0; j < e; ++j)
      if (d[i][j] <= 2) nb[i].push_back(j);
  std::vector<int> first = nb[0], glob = nb[0];
  glob.push_back(e);
  for (int j : first) nb[j].push_back(e);
  nb.push_back(glob);
  return nb;
}

int arg_int(const std::vector<std::string>& args, const std::string& name, int fallback) {
  for (size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == name) return std::stoi(args[i + 1]);
  return fallback;
}

P2M_BENCH_HELP("layer",
               "Measures one skeleton convolution: dog skeleton (28 slots), 6 -> 12 channels a slot, kernel 15,\n"
               "stride 2, reflect padding 7; forward and backward of square().mean() with respect to weight,\n"
               "bias and input, --iters 50 times after one warm-up, --batch 16, --window 64, --threads 2.\n"
               "Prints layer_ms (wall per forward+backward), gflops_useful (multiply-adds of the sparse\n"
               "neighbourhoods only), density (used weights / a dense layer's) and cpu_ms.\n"
               "--precision auto|fp32|bf16: the products' precision (default fp32).\n"
               "Peer: `/usr/bin/python3 ../shared/bench/p2m_reference.py --layer --iters 50`, the same layer.");

int bench_layer(const std::vector<std::string>& args) {
  using namespace p2m::nn;
  int threads = arg_int(args, "--threads", 2), iters = arg_int(args, "--iters", 50);
  int batch = arg_int(args, "--batch", 16), window = arg_int(args, "--window", 64);
  if (threads < 1 || threads > kMaxThreads || iters < 1 || batch < 1 || window < 16) {
    std::fprintf(stderr, "p2m-bench layer: expected --threads 1..%d, --iters >= 1, --batch >= 1, --window >= 16\n", kMaxThreads);
    return 2;
  }
  set_num_threads(threads);
  MatmulPrecision precision = MatmulPrecision::kFp32;
  std::string error;
  for (size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--precision" && !parse_precision(args[i + 1], &precision)) {
      std::fprintf(stderr, "p2m-bench layer: --precision expects auto, fp32 or bf16, got '%s'\n", args[i + 1].c_str());
      return 2;
    }
  if (!resolve_precision(precision, &precision, &error)) {
    std::fprintf(stderr, "p2m-bench layer: %s\n", error.c_str());
    return 2;
  }
  const PrecisionGuard products(precision);
  auto nb = dog_neighbourhoods();
  int slots = static_cast<int>(nb.size());
  auto plan = BlockConvPlan::make(BlockConvSpec{slots, 6, slots, 12, 15, 2, nb});
  Rng rng(24);
  Tensor w = Tensor::empty(Shape{static_cast<int>(plan->weight_count())});
  Tensor b = Tensor::empty(Shape{plan->out_channels()});
  for (int o = 0; o < slots; ++o) {
    Tensor wo = Tensor::empty(Shape{static_cast<int>(12 * plan->fan_in(o))});
    kaiming_uniform_(wo, plan->fan_in(o), rng);
    std::copy_n(wo.data(), wo.numel(), w.data() + plan->weight_offset(o));
  }
  bias_uniform_(b, plan->fan_in(0), rng);
  Tensor x = Tensor::empty(Shape{batch, slots * 6, window});
  normal_(x, 0.0f, 1.0f, rng);
  w.set_requires_grad(true);
  b.set_requires_grad(true);
  x.set_requires_grad(true);

  auto step = [&] {
    w.zero_grad();
    b.zero_grad();
    x.zero_grad();
    mean(square(skeleton_conv(x, w, b, plan, 7))).backward();
  };
  step();
  double t0 = now_s();
  std::clock_t c0 = std::clock();
  for (int i = 0; i < iters; ++i) step();
  double ms = (now_s() - t0) * 1000.0 / iters;
  // Process CPU time (all threads): tells a busy machine apart from a slow kernel.
  double cpu_ms = double(std::clock() - c0) * 1000.0 / CLOCKS_PER_SEC / iters;
  int t_out = plan->out_length(window + 14);
  double useful_flops = 3.0 * 2.0 * double(plan->forward_macs(batch, t_out));  // forward, input grad, weight grad
  double dense_weights = double(plan->in_channels()) * plan->out_channels() * 15;
  std::printf("{\"layer_ms\": %.3f, \"gflops_useful\": %.2f, \"threads\": %d, \"batch\": %d, \"window\": %d, \"slots\": %d, "
              "\"density\": %.3f, \"iters\": %d, \"cpu_ms\": %.3f, \"precision\": \"%s\"}\n",
              ms, useful_flops / (ms * 1e6), threads, batch, window, slots, double(plan->weight_count()) / dense_weights, iters,
              cpu_ms, precision_name(precision));
  return 0;
}

P2M_BENCH("layer", "[--threads N] [--iters N] [--batch B] [--window T] [--precision fp32|bf16|auto]  skeleton conv forward+backward (dog, 6->12, K15, s2)",
          bench_layer);

}  // namespace
}  // namespace p2m::bench
#endif
