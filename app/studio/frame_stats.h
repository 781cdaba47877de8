// UI frame-time statistics (mean and 95th percentile) measured while training runs.
#pragma once

#include <vector>

namespace p2m::studio {

class FrameStats {
 public:
  void add(double frame_ms) { samples_.push_back(frame_ms); }
  int count() const { return static_cast<int>(samples_.size()); }
  double mean_ms() const;
  // Nearest-rank percentile: the smallest sample with at least p of the samples at or below it.
  double percentile_ms(double p) const;
  void clear() { samples_.clear(); }

 private:
  std::vector<double> samples_;
};

}  // namespace p2m::studio
