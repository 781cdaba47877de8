// The CycleGAN history ("image") pool of generated windows for the discriminator steps: the critic
// sometimes sees older fakes, which damps oscillation between G and D.
#pragma once

#include <vector>

#include "retarget/nn/rng.h"
#include "retarget/nn/tensor.h"

namespace p2m::retarget {

// Keeps up to `capacity` windows [C, T]. For each window of a batch: while not full, store it and
// return it; once full, with probability p return a random stored window and store the new one in
// its place, otherwise return the new one. The randomness comes from the caller's Rng only.
class WindowPool {
 public:
  explicit WindowPool(int capacity = 20, float probability = 0.5f) : capacity_(capacity), probability_(probability) {}
  // fakes [B, C, T] (values only; no history) -> [B, C, T] for the critic.
  nn::Tensor query(const nn::Tensor& fakes, nn::Rng& rng);
  int size() const { return static_cast<int>(windows_.size()); }
  const std::vector<std::vector<float>>& windows() const { return windows_; }  // for checkpoints

 private:
  int capacity_;
  float probability_;
  std::vector<std::vector<float>> windows_;
};

// One pool per discriminator: generated target poses (pose D) and cycled source windows (motion D).
struct HistoryPool {
  explicit HistoryPool(int capacity = 20, float probability = 0.5f)
      : pose(capacity, probability), motion(capacity, probability) {}
  WindowPool pose;
  WindowPool motion;
};

}  // namespace p2m::retarget
