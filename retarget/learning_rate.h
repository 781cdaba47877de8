// The learning rate of each optimiser step, from the run's TrainConfig and the steps already taken.
#pragma once

#include <cstdint>

#include "retarget/config.h"

namespace p2m::retarget {

// The rate of the step after `steps_taken` steps: constant, or falling linearly so that the last step of
// the budget (schedule_steps - 1 taken) still moves by 1/schedule_steps of the first's rate; past the
// budget it is zero.
float learning_rate_at(const TrainConfig& train, int64_t steps_taken);

}  // namespace p2m::retarget
