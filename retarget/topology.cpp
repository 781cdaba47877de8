// Neighbourhoods by edge distance and chain pooling plans for the skeleton-aware layers.
#include "retarget/topology.h"

#include <algorithm>
#include <queue>
#include <string>

namespace p2m::retarget {
namespace {

struct Edge {
  int parent = 0;  // joint ids of the ORIGINAL skeleton: pooling keeps chain end points
  int child = 0;
  int top = 0;     // the original joint right below `parent` (the first member of the chain piece)
};

constexpr int kRoot = 0;

std::vector<std::vector<int>> neighbourhoods(const std::vector<Edge>& edges, int joint_count,
                                             const TopologyOptions& options) {
  const int e_count = static_cast<int>(edges.size());
  std::vector<std::vector<int>> at_joint(static_cast<size_t>(joint_count));
  for (int e = 0; e < e_count; ++e) {
    at_joint[edges[e].parent].push_back(e);
    at_joint[edges[e].child].push_back(e);
  }
  // Breadth-first search per edge over "shares a joint" stops at max_distance: O(E * |N|).
  std::vector<std::vector<int>> nb(static_cast<size_t>(e_count));
  std::vector<int> dist(static_cast<size_t>(e_count), -1);
  for (int s = 0; s < e_count; ++s) {
    std::fill(dist.begin(), dist.end(), -1);
    std::queue<int> q;
    dist[s] = 0;
    q.push(s);
    while (!q.empty()) {
      const int e = q.front();
      q.pop();
      nb[s].push_back(e);
      if (dist[e] == options.max_distance) continue;
      for (int j : {edges[e].parent, edges[e].child}) {
        for (int f : at_joint[j]) {
          if (dist[f] < 0) {
            dist[f] = dist[e] + 1;
            q.push(f);
          }
        }
      }
    }
    std::sort(nb[s].begin(), nb[s].end());
  }
  std::vector<int> global_reads;
  if (options.global == GlobalNeighbourhood::kReleased && e_count > 0) {
    global_reads = nb[0];
  } else {
    for (int e = 0; e < e_count; ++e) {
      if (edges[e].parent == kRoot || edges[e].child == kRoot) global_reads.push_back(e);
    }
  }
  const int global = e_count;
  for (int e : global_reads) nb[e].push_back(global);
  global_reads.push_back(global);
  nb.push_back(global_reads);
  return nb;
}

// Chains of edges: a chain starts at each edge leaving the root or a joint of degree > 2 and
// runs to a leaf or the next such joint, except through `continues` joints (last layer only).
std::vector<std::vector<int>> chains_of(const std::vector<Edge>& edges, int joint_count,
                                        const std::vector<bool>& continues) {
  std::vector<int> degree(static_cast<size_t>(joint_count), 0);
  std::vector<std::vector<int>> kids(static_cast<size_t>(joint_count));
  for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
    ++degree[edges[e].parent];
    ++degree[edges[e].child];
    kids[edges[e].parent].push_back(e);
  }
  std::vector<std::vector<int>> chains;
  // Explicit stack instead of recursion: a 1000-joint snake must not blow the call stack.
  struct Visit {
    int joint;
    std::vector<int> chain;
  };
  std::vector<Visit> stack;
  stack.push_back({kRoot, {}});
  while (!stack.empty()) {
    Visit v = std::move(stack.back());
    stack.pop_back();
    const auto& out = kids[v.joint];
    if (out.empty()) {
      if (!v.chain.empty()) chains.push_back(std::move(v.chain));
      continue;
    }
    const bool passes = v.joint != kRoot && degree[v.joint] == 2;
    int carry = -1;  // the kid edge that extends the arriving chain
    if (passes) {
      carry = out[0];
    } else if (v.joint != kRoot && !v.chain.empty()) {
      for (int e : out) {
        if (continues[edges[e].top]) carry = e;
      }
    }
    if (carry < 0 && !v.chain.empty()) chains.push_back(v.chain);
    // Push in reverse so kids are visited in index order, as a recursive walk would.
    for (auto it = out.rbegin(); it != out.rend(); ++it) {
      std::vector<int> chain;
      if (*it == carry) chain = v.chain;
      chain.push_back(*it);
      stack.push_back({edges[*it].child, std::move(chain)});
    }
  }
  return chains;
}

}  // namespace

Result<TopologyPlan> plan_topology(const std::vector<int>& parents, const TopologyOptions& options) {
  const int n = static_cast<int>(parents.size());
  if (n < 2) {
    return Status::error(format_error("topology", 0, "too few joints", "at least a root and the velocity node",
                                      std::to_string(n)));
  }
  if (parents[0] != -1) {
    return Status::error(format_error("topology", 0, "joint 0 must be the root", "parent -1",
                                      std::to_string(parents[0])));
  }
  for (int i = 1; i < n; ++i) {
    if (parents[i] < 0 || parents[i] >= i) {
      return Status::error(format_error("topology", 0, "bad parent of joint " + std::to_string(i),
                                        "a joint index in [0, " + std::to_string(i) + ")",
                                        std::to_string(parents[i])));
    }
  }
  if (options.layers < 1 || options.max_distance < 0) {
    return Status::error(format_error("topology", 0, "bad options", "layers >= 1 and max_distance >= 0",
                                      std::to_string(options.layers) + " layers, distance " +
                                          std::to_string(options.max_distance)));
  }
  std::vector<bool> continues(static_cast<size_t>(n), false);
  for (int c : options.chain_continues) {
    if (c <= 0 || c >= n) {
      return Status::error(format_error("topology", 0, "bad chain_continues joint", "an index in [1, " +
                                        std::to_string(n) + ")", std::to_string(c)));
    }
    continues[c] = true;
  }
  const std::vector<bool> no_continues(static_cast<size_t>(n), false);

  std::vector<Edge> edges;
  for (int i = 1; i < n; ++i) edges.push_back({parents[i], i, i});

  TopologyPlan plan;
  for (int layer = 0; layer < options.layers; ++layer) {
    const bool last = layer + 1 == options.layers;
    LayerPlan lp;
    const int e_count = static_cast<int>(edges.size());
    lp.in_slots = e_count + 1;
    lp.neighbours = neighbourhoods(edges, n, options);
    std::vector<Edge> pooled;
    for (const auto& chain : chains_of(edges, n, last ? continues : no_continues)) {
      const auto emit = [&](std::vector<int> group) {
        pooled.push_back({edges[group.front()].parent, edges[group.back()].child, edges[group.front()].top});
        lp.pool_groups.push_back(std::move(group));
      };
      if (last) {
        emit(chain);
        continue;
      }
      size_t start = 0;
      if (chain.size() % 2 == 1) {
        emit({chain[0]});  // an odd chain keeps its first edge alone
        start = 1;
      }
      for (size_t i = start; i + 1 < chain.size(); i += 2) emit({chain[i], chain[i + 1]});
    }
    lp.pool_groups.push_back({e_count});  // the global slot stays alone
    lp.out_slots = static_cast<int>(lp.pool_groups.size());
    plan.layers.push_back(std::move(lp));
    edges = std::move(pooled);
  }
  plan.final_slots = plan.layers.back().out_slots;
  return plan;
}

double mask_density(const LayerPlan& layer) {
  if (layer.in_slots == 0) return 0;
  size_t reads = 0;
  for (const auto& nb : layer.neighbours) reads += nb.size();
  return static_cast<double>(reads) / (static_cast<double>(layer.in_slots) * layer.in_slots);
}

}  // namespace p2m::retarget
