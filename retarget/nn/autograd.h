// The tape: every op that sees an input requiring grad records a Node; backward walks them in reverse.
// Each op's backward is written with differentiable ops, so with create_graph the gradients carry a graph.
#pragma once

#include <functional>
#include <vector>

#include "retarget/nn/tensor.h"

namespace p2m::nn {

// Returns one gradient per input of the node (undefined where needs[i] is false).
using BackwardFn = std::function<std::vector<Tensor>(const Tensor& d_out, const std::vector<bool>& needs)>;

struct Node {
  const char* name = "";
  std::vector<Tensor> inputs;
  BackwardFn backward;
};

// Whether ops record onto the tape (thread-local, on by default).
bool grad_enabled();

// Inference / cheap-path scope: nothing is recorded while it lives.
class NoGradGuard {
 public:
  NoGradGuard();
  ~NoGradGuard();
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  bool previous_;
};

// Attaches a Node to `out` when grad mode is on and some input requires grad; returns `out`.
Tensor record(Tensor out, const char* name, std::vector<Tensor> inputs, BackwardFn backward);

// d(sum_i <grad_outputs_i, outputs_i>)/d(inputs), like torch.autograd.grad. grad_outputs defaults to
// ones for one-element outputs. With create_graph the results are differentiable (double backward).
// An input the outputs do not depend on gets zeros.
std::vector<Tensor> grad(const std::vector<Tensor>& outputs, const std::vector<Tensor>& inputs,
                         bool create_graph = false, const std::vector<Tensor>& grad_outputs = {});

// Where a step's time goes, per op name (a development tool for p2m-bench; off unless switched on).
// Forward time of an op = wall time since the previous op recorded on this thread, so code between ops
// is charged to the next op; backward time = the op's backward function, the gradient graph it builds
// included. Only the calling thread's ops are seen (workers run inside ops).
struct OpProfile {
  const char* name = "";
  long long forward_calls = 0, backward_calls = 0;
  double forward_ms = 0, backward_ms = 0;
};
void set_op_profiling(bool on);
std::vector<OpProfile> op_profile();  // sorted by total time, largest first; clears the counts

}  // namespace p2m::nn
