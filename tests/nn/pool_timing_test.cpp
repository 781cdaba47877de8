// PoolTiming: the compute pool's accounting of a parallel step (p2m-bench iteration --profile 1), checked
// on a job whose worker half sleeps a known time while the caller's half is empty.
#include <doctest/doctest.h>

#include <chrono>
#include <thread>

#include "retarget/nn/parallel.h"

using namespace p2m::nn;

TEST_CASE("pool timing counts regions, the caller's wait and the workers' busy time, and nothing while off") {
  const int before = num_threads();
  set_num_threads(2);
  const auto sleep_in_worker_half = [](int64_t begin, int64_t) {
    if (begin > 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the second range: the worker's
  };
  set_pool_timing(false);
  parallel_for(2, sleep_in_worker_half);
  PoolTiming off = pool_timing();
  CHECK(off.jobs == 0);
  CHECK(off.region_s == 0.0);

  set_pool_timing(true);
  parallel_for(2, sleep_in_worker_half);
  parallel_for(1, sleep_in_worker_half);  // one item: runs on the caller, not a pool job
  const PoolTiming on = pool_timing();
  set_pool_timing(false);
  set_num_threads(before);
  CHECK(on.jobs == 1);
  CHECK(on.worker_busy_s >= 0.020);
  CHECK(on.caller_wait_s >= 0.015);  // the caller's own range is empty: it waits for the worker's sleep
  CHECK(on.region_s >= on.caller_wait_s);
  CHECK(on.region_s >= on.worker_busy_s - 0.001);
  CHECK(on.region_s < 5.0);
}
