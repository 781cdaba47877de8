#include "app/cli_retarget_options.h"

#include <CLI/CLI.hpp>

#include "app/cli_values.h"

namespace p2m::app {

void declare_retarget_options(CLI::App& cli, RetargetChoices* args, const std::string& cleanup_default) {
  cli.add_option("--cleanup", args->options.cleanup, "on (default: " + cleanup_default + ") or off (the raw network output)")
      ->type_name("on|off")->check(one_of({"on", "off"}));
  cli.add_option("--root", args->root,
                 "source (default: the root turns and travels as the source's, scaled) or network (G's own root)")
      ->type_name("FROM")->check(one_of(retarget::root_from_names()));
}

retarget::RetargetOptions retarget_options(const RetargetChoices& args) {
  retarget::RetargetOptions out = args.options;
  retarget::root_from_name(args.root, &out.root);  // one of its names: checked when parsed
  return out;
}

}  // namespace p2m::app
