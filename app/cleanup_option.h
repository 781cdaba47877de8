// `--cleanup on|off` of retarget and eval: whether the model's cleanup steps (grounding, foot lock) run.
#pragma once

#include "app/args.h"
#include "retarget/model.h"

namespace p2m::app {

inline Status parse_cleanup(const Args& args, retarget::RetargetOptions* options) {
  const std::string v = args.get("--cleanup", "on");
  if (v != "on" && v != "off")
    return Status::error(format_error("--cleanup", 0, "unknown cleanup setting", "on or off", "'" + v + "'"));
  options->cleanup = v == "on";
  return Status::ok();
}

}  // namespace p2m::app
