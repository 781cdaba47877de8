// Compute threads: a small pool over fixed chunks, so a given thread count always splits work the same
// way and every output element is computed in one chunk in one order (bit-identical runs); which thread
// takes which chunk varies and changes nothing.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace p2m::nn {

constexpr int kMaxThreads = 64;

// Process-wide setting, 1..kMaxThreads (default 1). Call it from the thread that runs the ops.
void set_num_threads(int n);
int num_threads();

// Calls fn(begin, end) on contiguous chunks of [0, n), a few per thread, taken first come first served;
// chunks are a fixed function of n, grain and num_threads(). Work below `grain` items per thread runs on
// the caller alone.
void parallel_for(int64_t n, const std::function<void(int64_t, int64_t)>& fn, int64_t grain = 1);

// Like parallel_for, but chunks are cut so that their total cost (cost[i] per item) is balanced.
void parallel_for_cost(const std::vector<int64_t>& cost, const std::function<void(int64_t, int64_t)>& fn);

}  // namespace p2m::nn
