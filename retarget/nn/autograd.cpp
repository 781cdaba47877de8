// The reverse-mode engine: topological walk from the outputs, gradients added (never assigned) per tensor.
#include "retarget/nn/autograd.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "retarget/nn/ops.h"
#include "retarget/nn/parallel.h"

namespace p2m::nn {
namespace {

thread_local bool g_grad_enabled = true;

bool g_profiling = false;
thread_local double g_last_record_ms = 0;
thread_local int g_backward_depth = 0;
std::map<std::string, OpProfile> g_profile;

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void charge_forward(const char* name) {
  const double t = now_ms();
  if (g_backward_depth == 0) {
    OpProfile& p = g_profile[name];
    p.name = name;
    p.forward_calls += 1;
    p.forward_ms += g_last_record_ms > 0 ? t - g_last_record_ms : 0;
  }
  g_last_record_ms = t;
}

struct Walk {
  std::vector<TensorImpl*> order;                    // post-order: inputs before the tensors using them
  std::unordered_map<TensorImpl*, bool> reaches;     // depends on some target
};

// Iterative DFS (graphs of forward kinematics are deep). `is_target` says where gradients are wanted.
Walk walk(const std::vector<Tensor>& outputs, const std::function<bool(TensorImpl*)>& is_target) {
  Walk w;
  struct Frame {
    TensorImpl* t;
    size_t next;
  };
  std::vector<Frame> stack;
  for (const Tensor& out : outputs) {
    if (!out.defined() || w.reaches.count(out.impl())) continue;
    w.reaches[out.impl()] = false;
    stack.push_back({out.impl(), 0});
    while (!stack.empty()) {
      Frame& f = stack.back();
      Node* node = f.t->grad_fn.get();
      if (node && f.next < node->inputs.size()) {
        TensorImpl* in = node->inputs[f.next++].impl();
        if (in && !w.reaches.count(in)) {
          w.reaches[in] = false;
          stack.push_back({in, 0});
        }
        continue;
      }
      bool r = is_target(f.t);
      if (node)
        for (const Tensor& in : node->inputs)
          if (in.defined() && w.reaches[in.impl()]) r = true;
      w.reaches[f.t] = r;
      w.order.push_back(f.t);
      stack.pop_back();
    }
  }
  return w;
}

// Whether `sum` may be added to in place: a plain value (no graph) that nothing else holds or views.
bool sole_plain_value(const Tensor& sum) {
  const TensorImpl* impl = sum.impl();
  return !g_grad_enabled && !impl->grad_fn && !impl->requires_grad && sum.impl_ptr().use_count() == 1 &&
         impl->data.use_count() == 1;
}

// dst += src over n floats, split across the pool.
void add_into(float* dst, const float* src, int64_t n) {
  parallel_for(n, [&](int64_t s, int64_t e) {
    for (int64_t k = s; k < e; ++k) dst[k] += src[k];
  }, 1 << 14);
}

void accumulate(std::unordered_map<TensorImpl*, Tensor>& grads, TensorImpl* t, const Tensor& g) {
  auto it = grads.find(t);
  if (it == grads.end()) {
    grads.emplace(t, g);
  } else if (sole_plain_value(it->second) && it->second.shape() == g.shape()) {
    // Without create_graph the running sum is nobody else's: add into it instead of allocating a new one.
    add_into(it->second.data(), g.data(), g.numel());
  } else {
    it->second = add(it->second, g);
  }
}

// Runs the backward pass; returns the accumulated gradient of every tensor in `keep`.
std::unordered_map<TensorImpl*, Tensor> run(const std::vector<Tensor>& outputs, const std::vector<Tensor>& seeds,
                                            const std::function<bool(TensorImpl*)>& is_target,
                                            const std::unordered_set<TensorImpl*>& keep, bool create_graph,
                                            bool into_leaves) {
  Walk w = walk(outputs, is_target);
  std::unordered_map<TensorImpl*, Tensor> grads;
  bool previous = g_grad_enabled;
  g_grad_enabled = create_graph;
  for (size_t i = 0; i < outputs.size(); ++i)
    if (w.reaches[outputs[i].impl()]) accumulate(grads, outputs[i].impl(), seeds[i]);
  for (auto it = w.order.rbegin(); it != w.order.rend(); ++it) {
    TensorImpl* t = *it;
    auto git = grads.find(t);
    if (git == grads.end() || !w.reaches[t]) continue;
    Tensor g = git->second;
    if (!keep.count(t)) grads.erase(git);
    if (!t->grad_fn) {
      if (into_leaves && t->requires_grad) {
        if (!t->grad) {
          t->grad = alloc_floats(t->shape.numel());
          std::fill_n(t->grad.get(), t->shape.numel(), 0.0f);
        }
        add_into(t->grad.get(), g.data(), t->shape.numel());
      }
      continue;
    }
    Node& node = *t->grad_fn;
    std::vector<bool> needs(node.inputs.size());
    bool any = false;
    for (size_t k = 0; k < node.inputs.size(); ++k) {
      needs[k] = node.inputs[k].defined() && node.inputs[k].requires_grad() && w.reaches[node.inputs[k].impl()];
      any = any || needs[k];
    }
    if (!any) continue;
    const double t0 = g_profiling ? now_ms() : 0;
    if (g_profiling) ++g_backward_depth;
    std::vector<Tensor> in_grads = node.backward(g, needs);
    if (g_profiling) {
      --g_backward_depth;
      OpProfile& p = g_profile[node.name];
      p.name = node.name;
      p.backward_calls += 1;
      g_last_record_ms = now_ms();
      p.backward_ms += g_last_record_ms - t0;
    }
    for (size_t k = 0; k < node.inputs.size(); ++k) {
      if (!needs[k] || k >= in_grads.size() || !in_grads[k].defined()) continue;
      P2M_NN_CHECK(in_grads[k].shape() == node.inputs[k].shape(), node.name,
                   "backward produced gradient " + in_grads[k].shape().str() + " for input " +
                       std::to_string(k) + " of shape " + node.inputs[k].shape().str());
      accumulate(grads, node.inputs[k].impl(), in_grads[k]);
    }
  }
  g_grad_enabled = previous;
  return grads;
}

Tensor seed_for(const Tensor& out, const std::vector<Tensor>& grad_outputs, size_t i, const char* op) {
  if (i < grad_outputs.size() && grad_outputs[i].defined()) {
    P2M_NN_CHECK(grad_outputs[i].shape() == out.shape(), op,
                 "grad_output " + grad_outputs[i].shape().str() + " for output " + out.shape().str());
    return grad_outputs[i];
  }
  P2M_NN_CHECK(out.numel() == 1, op, "implicit gradient only for one-element outputs; found " + out.shape().str());
  return Tensor::ones(out.shape());
}

}  // namespace

bool grad_enabled() { return g_grad_enabled; }

NoGradGuard::NoGradGuard() : previous_(g_grad_enabled) { g_grad_enabled = false; }
NoGradGuard::~NoGradGuard() { g_grad_enabled = previous_; }

void set_op_profiling(bool on) {
  g_profiling = on;
  g_last_record_ms = 0;
}

std::vector<OpProfile> op_profile() {
  std::vector<OpProfile> out;
  for (auto& [name, p] : g_profile) out.push_back(p);
  g_profile.clear();
  std::sort(out.begin(), out.end(), [](const OpProfile& a, const OpProfile& b) {
    return a.forward_ms + a.backward_ms > b.forward_ms + b.backward_ms;
  });
  return out;
}

Tensor record(Tensor out, const char* name, std::vector<Tensor> inputs, BackwardFn backward) {
  if (g_profiling) charge_forward(name);
  if (!g_grad_enabled) return out;
  bool any = false;
  for (const Tensor& in : inputs) any = any || (in.defined() && in.requires_grad());
  if (!any) return out;
  auto node = std::make_shared<Node>();
  node->name = name;
  node->inputs = std::move(inputs);
  node->backward = std::move(backward);
  out.impl()->grad_fn = std::move(node);
  return out;
}

std::vector<Tensor> grad(const std::vector<Tensor>& outputs, const std::vector<Tensor>& inputs, bool create_graph,
                         const std::vector<Tensor>& grad_outputs) {
  std::vector<Tensor> seeds;
  for (size_t i = 0; i < outputs.size(); ++i) seeds.push_back(seed_for(outputs[i], grad_outputs, i, "grad"));
  std::unordered_set<TensorImpl*> targets;
  for (const Tensor& in : inputs) {
    P2M_NN_CHECK(in.requires_grad(), "grad", "every input must require grad (set_requires_grad on the leaf)");
    targets.insert(in.impl());
  }
  auto grads = run(outputs, seeds, [&](TensorImpl* t) { return targets.count(t) > 0; }, targets, create_graph, false);
  std::vector<Tensor> result;
  for (const Tensor& in : inputs) {
    auto it = grads.find(in.impl());
    result.push_back(it != grads.end() ? it->second : Tensor::zeros(in.shape()));
  }
  return result;
}

void Tensor::backward() const {
  std::vector<Tensor> outs{*this};
  std::vector<Tensor> seeds{seed_for(*this, {}, 0, "backward")};
  run(outs, seeds, [](TensorImpl* t) { return !t->grad_fn && t->requires_grad; }, {}, false, true);
}

}  // namespace p2m::nn
