// Group maps as LinearMaps: the adjoint uses the precomputed transpose, so both directions gather
// (each output row written by one thread, terms in a fixed order).
#include "retarget/nn/group_map.h"

#include <algorithm>

#include "retarget/nn/layout.h"
#include "retarget/nn/linear_map.h"
#include "retarget/nn/parallel.h"

namespace p2m::nn {
namespace {

class GroupLinearMap final : public LinearMap {
 public:
  GroupLinearMap(Shape in, Shape out, GroupMapPlanPtr plan) : LinearMap(in, out), plan_(std::move(plan)) {}
  const char* name() const override { return "group_map"; }
  void forward(const float* x, float* y) const override {
    const auto& sp = plan_->spec();
    run(x, y, sp.sources, sp.n_in_groups, sp.n_out_groups);
  }
  void adjoint(const float* y, float* x) const override {
    const auto& sp = plan_->spec();
    run(y, x, plan_->transposed(), sp.n_out_groups, sp.n_in_groups);
  }

 private:
  void run(const float* a, float* b, const std::vector<std::vector<std::pair<int, float>>>& src, int ga, int gb) const {
    int batch = in_shape[0], t = in_shape[2], c = plan_->spec().channels;
    const int64_t row = int64_t(c) * t;  // one group of one batch element, contiguous
    const auto a_at = Layout<3>::row_major("group_map source [B, group, (c, t)]", batch, ga, row);
    const auto b_at = Layout<3>::row_major("group_map destination [B, group, (c, t)]", batch, gb, row);
    parallel_for(int64_t(batch) * gb, [&](int64_t s, int64_t e) {
      for (int64_t r = s; r < e; ++r) {
        int64_t bi = r / gb, g = r % gb;
        float* dst = b + b_at.row({bi, g, 0}, row);
        std::fill_n(dst, row, 0.0f);
        for (auto [m, wgt] : src[g]) {
          const float* p = a + a_at.row({bi, m, 0}, row);
          for (int64_t i = 0; i < row; ++i) dst[i] += wgt * p[i];
        }
      }
    }, 16);
  }
  GroupMapPlanPtr plan_;
};

}  // namespace

std::shared_ptr<const GroupMapPlan> GroupMapPlan::make(GroupMapSpec spec) {
  const char* op = "GroupMapPlan::make";
  P2M_NN_CHECK(spec.n_in_groups > 0 && spec.n_out_groups > 0 && spec.channels > 0, op, "group counts and channels must be positive");
  P2M_NN_CHECK(static_cast<int>(spec.sources.size()) == spec.n_out_groups, op,
               "sources lists " + std::to_string(spec.sources.size()) + " output groups; expected " + std::to_string(spec.n_out_groups));
  auto plan = std::shared_ptr<GroupMapPlan>(new GroupMapPlan());
  plan->transposed_.resize(spec.n_in_groups);
  for (int g = 0; g < spec.n_out_groups; ++g)
    for (auto [m, w] : spec.sources[g]) {
      P2M_NN_CHECK(m >= 0 && m < spec.n_in_groups, op,
                   "output group " + std::to_string(g) + " reads group " + std::to_string(m) + " of " + std::to_string(spec.n_in_groups));
      plan->transposed_[m].push_back({g, w});
    }
  plan->spec_ = std::move(spec);
  return plan;
}

std::shared_ptr<const GroupMapPlan> GroupMapPlan::mean_pool(int n_in_groups, int channels,
                                                            const std::vector<std::vector<int>>& members) {
  GroupMapSpec spec{n_in_groups, static_cast<int>(members.size()), channels, {}};
  for (const auto& ms : members) {
    P2M_NN_CHECK(!ms.empty(), "GroupMapPlan::mean_pool", "a pooled group has no members");
    std::vector<std::pair<int, float>> s;
    for (int m : ms) s.push_back({m, 1.0f / static_cast<float>(ms.size())});
    spec.sources.push_back(std::move(s));
  }
  return make(std::move(spec));
}

std::shared_ptr<const GroupMapPlan> GroupMapPlan::copy_unpool(int n_out_groups, int channels,
                                                              const std::vector<std::vector<int>>& members) {
  GroupMapSpec spec{static_cast<int>(members.size()), n_out_groups, channels, {}};
  spec.sources.resize(n_out_groups);
  for (int g = 0; g < static_cast<int>(members.size()); ++g)
    for (int m : members[g]) {
      P2M_NN_CHECK(m >= 0 && m < n_out_groups, "GroupMapPlan::copy_unpool", "member " + std::to_string(m) + " out of range");
      spec.sources[m].push_back({g, 1.0f});
    }
  return make(std::move(spec));
}

Tensor group_map(const Tensor& x, const GroupMapPlanPtr& plan) {
  const auto& sp = plan->spec();
  P2M_NN_CHECK(x.rank() == 3 && x.dim(1) == sp.n_in_groups * sp.channels, "group_map",
               "input " + x.shape().str() + " where the plan expects [B, " + std::to_string(sp.n_in_groups * sp.channels) + ", T]");
  Shape out{x.dim(0), sp.n_out_groups * sp.channels, x.dim(2)};
  return apply_map(std::make_shared<GroupLinearMap>(x.shape(), out, plan), x);
}

}  // namespace p2m::nn
