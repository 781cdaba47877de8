// Compute threads: a small pool with fixed static partitioning, so a given thread count always splits
// work the same way and every output element is computed by one thread in one order (bit-identical runs).
#pragma once

#include <chrono>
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

// Where a multi-threaded step's wall time goes, for benchmarks (p2m-bench iteration --profile 1): counted
// only while enabled, at two clock reads per job. Serial time is the wall time outside the regions.
struct PoolTiming {
  int64_t jobs = 0;          // parallel regions run on the pool
  double region_s = 0;       // the caller's wall time inside them
  double caller_wait_s = 0;  // of that, waiting for the other threads after finishing its own range
  double worker_busy_s = 0;  // summed over the workers: time spent running their ranges
};
void set_pool_timing(bool on);  // also resets the counts
PoolTiming pool_timing();

// Holds: while a ComputeHold is alive anywhere in the process, a thread that yields to holds waits at
// the start of its next parallel_for (or parallel_for_cost) until no hold is left, or for at most
// kMaxHoldWait per call. A GUI thread holds the cores while it draws a frame, so the frame does not
// share them with training ops whose threads would be preempted mid-range (each such op waits for
// its slowest range, so contention costs the training more than the frame's own CPU time). Values
// are unaffected: only when the ops run changes. The wait is bounded so that no hold, however
// long, can stall a yielding thread for good.
constexpr auto kMaxHoldWait = std::chrono::milliseconds(100);
class ComputeHold {
 public:
  ComputeHold();
  ~ComputeHold();
  ComputeHold(const ComputeHold&) = delete;
  ComputeHold& operator=(const ComputeHold&) = delete;
};
// Whether the calling thread waits for holds (default: no). A training thread opts in.
void set_thread_yields_to_holds(bool yields);
// Holds alive now, and how many times a yielding thread has waited for one (for tests and stats).
int active_holds();
int64_t hold_waits();

}  // namespace p2m::nn
