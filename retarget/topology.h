// Skeleton-aware topology (docs/method.md §3): the slots, neighbourhoods and pooling groups
// that the skeleton convolution and pooling layers of the nn need, from a parents array.
#pragma once

#include <vector>

#include "engine/status.h"

namespace p2m::retarget {

// Which edges the global slot (the last slot of a layer) reads and is read by.
enum class GlobalNeighbourhood {
  kFixed,     // every edge touching the root (the default; what the paper describes)
  kReleased,  // edge 0's neighbourhood only, as the authors' released code does
};
// How many values the enum has (the model file checks stored values against it); keep kReleased last.
inline constexpr int kGlobalNeighbourhoodCount = static_cast<int>(GlobalNeighbourhood::kReleased) + 1;

struct TopologyOptions {
  GlobalNeighbourhood global = GlobalNeighbourhood::kFixed;
  int layers = 2;        // pooling layers; the last one collapses whole chains
  int max_distance = 2;  // N(i) = { j : edge distance(i, j) <= max_distance }
  // Joints c whose edge (parent(c), c) continues the chain arriving at parent(c) in the last
  // (whole-chain) layer although parent(c) branches. Pairing uses this to make a spine that
  // branches twice (legs, then arms) one chain, like the dog's. Empty: split at every branch.
  std::vector<int> chain_continues;
};

// One encoder layer: convolution over in_slots, then pooling to out_slots.
struct LayerPlan {
  int in_slots = 0;
  int out_slots = 0;
  std::vector<std::vector<int>> neighbours;   // [in_slots]: input slots read by each slot, sorted
  std::vector<std::vector<int>> pool_groups;  // [out_slots]: input slots averaged (unpool copies back)
};

struct TopologyPlan {
  std::vector<LayerPlan> layers;
  int final_slots = 0;
};

// `parents`: parents[0] == -1, parents[i] < i; every joint including End Sites AND the appended
// velocity node (a virtual child of the root, the last entry). With J = parents.size(), slot s
// of layer 0 is the edge (parents[s+1], s+1) for s < J-1 and the global slot is J-1. This is the
// reference's numbering: feature slot s (rotation of joint s, the velocity last; features.h) is
// slot s here, so a slot mostly holds the rotation that orients its own bone.
Result<TopologyPlan> plan_topology(const std::vector<int>& parents, const TopologyOptions& options = {});

// Share of (output slot, input slot) pairs that the mask lets through: sum |N(i)| / S^2.
double mask_density(const LayerPlan& layer);

}  // namespace p2m::retarget
