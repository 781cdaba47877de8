// Clip: a skeleton with one motion, as loaded from a file; the unit every reader returns.
#pragma once

#include <optional>
#include <string>

#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/up_axis.h"

namespace p2m::engine {

struct Clip {
  std::string source;  // file path (for messages)
  std::string name;    // clip or animation name
  Skeleton skeleton;
  Motion motion;
  // Set when the format or the producer fixes the up axis (glTF: +Y; a retarget: the target's);
  // analyses of the clip take it instead of guessing (a guess is fooled by a long tail dipping below
  // the feet, or by a root that stands on the ground).
  std::optional<UpAxis> up;
};

}  // namespace p2m::engine
