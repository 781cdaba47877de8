// Frame statistics: plain mean and nearest-rank percentile over every sample kept.
#include "app/studio/frame_stats.h"

#include <algorithm>
#include <cmath>

namespace p2m::studio {

double FrameStats::mean_ms() const {
  if (samples_.empty()) return 0;
  double sum = 0;
  for (double s : samples_) sum += s;
  return sum / static_cast<double>(samples_.size());
}

double FrameStats::percentile_ms(double p) const {
  if (samples_.empty()) return 0;
  std::vector<double> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  const double rank = std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(sorted.size()));
  const size_t index = rank < 1 ? 0 : static_cast<size_t>(rank) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

}  // namespace p2m::studio
