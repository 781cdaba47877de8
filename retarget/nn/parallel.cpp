// The compute pool: N-1 workers plus the calling thread, one contiguous range each, no work stealing.
#include "retarget/nn/parallel.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "retarget/nn/tensor.h"

namespace p2m::nn {
namespace {

thread_local bool t_inside_pool = false;
thread_local bool t_yields_to_holds = false;

// The holds (ComputeHold): a count, and a condition a yielding thread waits on while it is positive.
std::atomic<int> g_holds{0};
std::atomic<int64_t> g_hold_waits{0};
std::mutex g_hold_mu;
std::condition_variable g_hold_released;

// At the start of a parallel op on a yielding thread: a relaxed load when nothing holds.
inline void yield_to_holds() {
  if (!t_yields_to_holds || g_holds.load(std::memory_order_acquire) == 0) return;
  g_hold_waits.fetch_add(1, std::memory_order_relaxed);
  std::unique_lock<std::mutex> lock(g_hold_mu);
  g_hold_released.wait_for(lock, kMaxHoldWait, [] { return g_holds.load(std::memory_order_acquire) == 0; });
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// PoolTiming's counts, in nanoseconds (atomics: workers add their own).
std::atomic<bool> g_timing{false};
std::atomic<int64_t> g_jobs{0}, g_region_ns{0}, g_wait_ns{0}, g_busy_ns{0};

inline int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Hand-offs happen ~400 times per training step (counted), often for well under a millisecond of work,
// so both sides spin briefly before sleeping: waking a sleeping worker is slow in a VM (measured: the
// 2-thread step lost ~15 % to it). Spinning is bounded (kSpin), so
// an idle pool sleeps and leaves the cores to the GUI.
constexpr auto kSpin = std::chrono::microseconds(100);

template <class Ready>
bool spin_until(Ready ready) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
      cpu_relax();
    }
    if (std::chrono::steady_clock::now() >= until) return ready();
  }
}

class Pool {
 public:
  explicit Pool(int n) : n_(n) {
    for (int i = 1; i < n; ++i) workers_.emplace_back([this, i] { loop(i); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_.store(true, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
    }
    cv_.notify_all();
    for (auto& w : workers_) w.join();
  }
  int size() const { return n_; }

  // Runs job(i) for i in [0, n_), job(0) on the caller; returns when all are done. Callers from
  // different threads take turns: the pool runs one job at a time.
  void run(const std::function<void(int)>& job) {
    std::lock_guard<std::mutex> turn(run_mu_);
    const bool timed = g_timing.load(std::memory_order_relaxed);
    const int64_t start = timed ? now_ns() : 0;
    job_ = &job;
    pending_.store(n_ - 1, std::memory_order_relaxed);
    {
      // Under mu_ so that a worker deciding to sleep cannot miss the new generation.
      std::lock_guard<std::mutex> lock(mu_);
      generation_.fetch_add(1, std::memory_order_release);
    }
    cv_.notify_all();
    t_inside_pool = true;
    job(0);
    t_inside_pool = false;
    const int64_t own_done = timed ? now_ns() : 0;
    auto all_done = [this] { return pending_.load(std::memory_order_acquire) == 0; };
    if (!spin_until(all_done)) {
      std::unique_lock<std::mutex> lock(mu_);
      done_cv_.wait(lock, all_done);
    }
    job_ = nullptr;
    if (timed) {
      const int64_t end = now_ns();
      g_jobs.fetch_add(1, std::memory_order_relaxed);
      g_region_ns.fetch_add(end - start, std::memory_order_relaxed);
      g_wait_ns.fetch_add(end - own_done, std::memory_order_relaxed);
    }
  }

 private:
  void loop(int index) {
    t_inside_pool = true;
    uint64_t seen = 0;
    for (;;) {
      auto fresh = [&] { return generation_.load(std::memory_order_acquire) != seen; };
      if (!spin_until(fresh)) {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, fresh);
      }
      seen = generation_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_relaxed)) return;
      if (g_timing.load(std::memory_order_relaxed)) {
        const int64_t t0 = now_ns();
        (*job_)(index);
        g_busy_ns.fetch_add(now_ns() - t0, std::memory_order_relaxed);
      } else {
        (*job_)(index);
      }
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(mu_);  // pairs with the caller's predicate check under mu_
        done_cv_.notify_one();
      }
    }
  }

  int n_;
  std::vector<std::thread> workers_;
  std::mutex run_mu_, mu_;
  std::condition_variable cv_, done_cv_;
  const std::function<void(int)>* job_ = nullptr;  // published by the generation's release store
  std::atomic<int> pending_{0};
  std::atomic<uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
};

int g_threads = 1;
std::unique_ptr<Pool> g_pool;

}  // namespace

void set_num_threads(int n) {
  P2M_NN_CHECK(n >= 1 && n <= kMaxThreads, "set_num_threads",
               "thread count must be 1.." + std::to_string(kMaxThreads) + "; found " + std::to_string(n));
  if (n == g_threads) return;
  g_pool.reset();
  g_threads = n;
  if (n > 1) g_pool = std::make_unique<Pool>(n);
}

int num_threads() { return g_threads; }

ComputeHold::ComputeHold() { g_holds.fetch_add(1, std::memory_order_acq_rel); }

ComputeHold::~ComputeHold() {
  {
    // Under the mutex, so that a thread checking the count before it sleeps cannot miss the release.
    std::lock_guard<std::mutex> lock(g_hold_mu);
    g_holds.fetch_sub(1, std::memory_order_acq_rel);
  }
  g_hold_released.notify_all();
}

void set_pool_timing(bool on) {
  g_jobs = 0;
  g_region_ns = 0;
  g_wait_ns = 0;
  g_busy_ns = 0;
  g_timing.store(on, std::memory_order_relaxed);
}

PoolTiming pool_timing() {
  PoolTiming t;
  t.jobs = g_jobs.load(std::memory_order_relaxed);
  t.region_s = 1e-9 * static_cast<double>(g_region_ns.load(std::memory_order_relaxed));
  t.caller_wait_s = 1e-9 * static_cast<double>(g_wait_ns.load(std::memory_order_relaxed));
  t.worker_busy_s = 1e-9 * static_cast<double>(g_busy_ns.load(std::memory_order_relaxed));
  return t;
}

void set_thread_yields_to_holds(bool yields) { t_yields_to_holds = yields; }
int active_holds() { return g_holds.load(std::memory_order_acquire); }
int64_t hold_waits() { return g_hold_waits.load(std::memory_order_relaxed); }

void parallel_for(int64_t n, const std::function<void(int64_t, int64_t)>& fn, int64_t grain) {
  if (n <= 0) return;
  yield_to_holds();
  int parts = g_threads;
  if (t_inside_pool || parts == 1 || n < 2 * grain || n < parts) {
    fn(0, n);
    return;
  }
  g_pool->run([&](int i) {
    int64_t begin = n * i / parts, end = n * (i + 1) / parts;
    if (begin < end) fn(begin, end);
  });
}

void parallel_for_cost(const std::vector<int64_t>& cost, const std::function<void(int64_t, int64_t)>& fn) {
  int64_t n = static_cast<int64_t>(cost.size());
  if (n <= 0) return;
  yield_to_holds();
  int parts = g_threads;
  if (t_inside_pool || parts == 1 || n < parts) {
    fn(0, n);
    return;
  }
  // Cut where the prefix cost crosses i/parts of the total: a fixed function of the costs.
  std::vector<int64_t> cut(parts + 1, n);
  cut[0] = 0;
  int64_t total = 0;
  for (int64_t c : cost) total += c;
  int64_t acc = 0;
  int next = 1;
  for (int64_t i = 0; i < n && next < parts; ++i) {
    acc += cost[i];
    while (next < parts && acc * parts >= total * next) cut[next++] = i + 1;
  }
  g_pool->run([&](int i) {
    if (cut[i] < cut[i + 1]) fn(cut[i], cut[i + 1]);
  });
}

}  // namespace p2m::nn
