#include "retarget/learning_rate.h"

#include <algorithm>

namespace p2m::retarget {

float learning_rate_at(const TrainConfig& train, int64_t steps_taken) {
  if (train.learning_rate_schedule == LearningRateSchedule::kConstant) return train.learning_rate;
  const double budget = std::max(1, train.schedule_steps);  // at least 1 by check_config; never a division by 0
  const double left = 1.0 - static_cast<double>(steps_taken) / budget;
  return static_cast<float>(train.learning_rate * std::clamp(left, 0.0, 1.0));
}

}  // namespace p2m::retarget
