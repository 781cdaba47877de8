// ComputeHold: a thread that yields to holds starts no parallel op while a hold is alive (up to
// kMaxHoldWait per op), and a thread that does not yield never waits.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "retarget/nn/parallel.h"

using namespace p2m::nn;
using Clock = std::chrono::steady_clock;

namespace {

// Runs one parallel_for on a new thread (yielding to holds or not) and records when its body ran.
struct OpThread {
  std::atomic<bool> ran{false};
  Clock::time_point ran_at{};
  std::thread thread;
  explicit OpThread(bool yields) {
    thread = std::thread([this, yields] {
      set_thread_yields_to_holds(yields);
      parallel_for(8, [this](int64_t, int64_t) {
        ran_at = Clock::now();
        ran.store(true);
      });
    });
  }
  void join() { thread.join(); }
};

// Waits (bounded) until a yielding thread has reached the hold: hold_waits() counts its wait.
bool wait_for_waiters(int64_t before) {
  const auto until = Clock::now() + std::chrono::seconds(10);
  while (hold_waits() == before && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return hold_waits() > before;
}

// The op ran after `released_at`, or (on a machine so loaded that the test's sleeps outlasted the
// bound) after waiting its full kMaxHoldWait since `waiting_since`: never while held within the bound.
bool ran_only_when_allowed(const OpThread& op, Clock::time_point released_at, Clock::time_point waiting_since) {
  return op.ran_at >= released_at || op.ran_at - waiting_since >= kMaxHoldWait - std::chrono::milliseconds(1);
}

}  // namespace

TEST_CASE("a yielding thread's parallel op waits for the hold to be released") {
  const int64_t before = hold_waits();
  Clock::time_point released_at, waiting_since;
  std::unique_ptr<OpThread> op;
  {
    ComputeHold hold;
    CHECK(active_holds() == 1);
    op = std::make_unique<OpThread>(true);
    REQUIRE(wait_for_waiters(before));
    waiting_since = Clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    released_at = Clock::now();
  }
  CHECK(active_holds() == 0);
  op->join();
  REQUIRE(op->ran.load());
  CHECK(ran_only_when_allowed(*op, released_at, waiting_since));
}

TEST_CASE("a thread that does not yield runs its parallel ops through a hold") {
  const int64_t before = hold_waits();
  ComputeHold hold;
  OpThread op(false);
  op.join();
  CHECK(op.ran.load());
  CHECK(hold_waits() == before);
}

TEST_CASE("a hold that is never released stalls a yielding op for at most kMaxHoldWait") {
  ComputeHold hold;
  const auto start = Clock::now();
  OpThread op(true);
  op.join();  // returns: the wait is bounded
  CHECK(op.ran.load());
  CHECK(op.ran_at - start >= kMaxHoldWait - std::chrono::milliseconds(1));
}

TEST_CASE("holds nest: a yielding op waits until the last one ends") {
  const int64_t before = hold_waits();
  auto outer = std::make_unique<ComputeHold>();
  auto inner = std::make_unique<ComputeHold>();
  CHECK(active_holds() == 2);
  OpThread op(true);
  REQUIRE(wait_for_waiters(before));
  const auto waiting_since = Clock::now();
  inner.reset();
  CHECK(active_holds() == 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto released_at = Clock::now();
  outer.reset();
  op.join();
  REQUIRE(op.ran.load());
  CHECK(ran_only_when_allowed(op, released_at, waiting_since));
  CHECK(active_holds() == 0);
}
