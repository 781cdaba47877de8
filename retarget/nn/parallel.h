// Compute threads: a small pool with fixed static partitioning, so a given thread count always splits
// work the same way and every output element is computed by one thread in one order (bit-identical runs).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace p2m::nn {

constexpr int kMaxThreads = 64;

// Process-wide setting, 1..kMaxThreads (default 1). Call it from the thread that runs the ops.
void set_num_threads(int n);
int num_threads();

// Calls fn(begin, end) on contiguous ranges of [0, n), one per thread; ranges are a fixed function of
// n and num_threads(). Work below `grain` items per thread runs on the caller alone.
void parallel_for(int64_t n, const std::function<void(int64_t, int64_t)>& fn, int64_t grain = 1);

// Like parallel_for, but ranges are cut so that their total cost (cost[i] per item) is balanced.
void parallel_for_cost(const std::vector<int64_t>& cost, const std::function<void(int64_t, int64_t)>& fn);

}  // namespace p2m::nn
