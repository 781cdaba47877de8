// The options every command that retargets takes (`retarget`, `eval`): --cleanup and --root, one
// declaration so their names, help and checks cannot drift apart.
#pragma once

#include <string>

#include "retarget/model.h"

namespace CLI {
class App;
}

namespace p2m::app {

struct RetargetChoices {
  retarget::RetargetOptions options;
  std::string root = "source";  // a name of root_from_names(), checked when parsed
};

// `cleanup_default` ends the --cleanup help: what "on" means for this command.
void declare_retarget_options(CLI::App& cli, RetargetChoices* args, const std::string& cleanup_default);

// The options as parsed (the root by its name).
retarget::RetargetOptions retarget_options(const RetargetChoices& args);

}  // namespace p2m::app
