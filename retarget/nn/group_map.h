// Fixed linear maps between channel groups of [B, G * c, T] tensors: output group g is a weighted sum of
// listed input groups (skeleton pooling = mean of members, unpooling = copy to members).
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "retarget/nn/tensor.h"

namespace p2m::nn {

struct GroupMapSpec {
  int n_in_groups = 0, n_out_groups = 0, channels = 0;  // channels per group, same both sides
  std::vector<std::vector<std::pair<int, float>>> sources;  // per output group: (input group, weight)
};

class GroupMapPlan {
 public:
  static std::shared_ptr<const GroupMapPlan> make(GroupMapSpec spec);  // aborts on an inconsistent spec
  // Output group g = mean of members[g] (skeleton pooling).
  static std::shared_ptr<const GroupMapPlan> mean_pool(int n_in_groups, int channels, const std::vector<std::vector<int>>& members);
  // Every member m of members[g] gets a copy of input group g (skeleton unpooling).
  static std::shared_ptr<const GroupMapPlan> copy_unpool(int n_out_groups, int channels, const std::vector<std::vector<int>>& members);

  const GroupMapSpec& spec() const { return spec_; }
  const std::vector<std::vector<std::pair<int, float>>>& transposed() const { return transposed_; }

 private:
  GroupMapSpec spec_;
  std::vector<std::vector<std::pair<int, float>>> transposed_;  // per input group: (output group, weight)
};
using GroupMapPlanPtr = std::shared_ptr<const GroupMapPlan>;

// x [B, n_in_groups * c, T] -> [B, n_out_groups * c, T].
Tensor group_map(const Tensor& x, const GroupMapPlanPtr& plan);

}  // namespace p2m::nn
