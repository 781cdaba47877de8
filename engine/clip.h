// Clip: a skeleton with one motion, as loaded from a file; the unit every reader returns.
#pragma once

#include <string>

#include "engine/motion.h"
#include "engine/skeleton.h"

namespace p2m::engine {

struct Clip {
  std::string source;  // file path (for messages)
  std::string name;    // clip or animation name
  Skeleton skeleton;
  Motion motion;
};

}  // namespace p2m::engine
