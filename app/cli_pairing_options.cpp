// The pairing overrides of the command line: dropped joints and end-effector maps.
#include "app/cli_pairing_options.h"

#include <optional>

#include <CLI/CLI.hpp>

#include "app/cli_values.h"

namespace p2m::app {
namespace {

using retarget::Role;

// ROLE=JOINT with a known role and a non-empty joint name.
std::optional<std::pair<Role, std::string>> parse_ee(const std::string& v) {
  const size_t eq = v.find('=');
  Role role{};
  if (eq == std::string::npos || eq == 0 || eq + 1 == v.size() || !retarget::role_from_name(v.substr(0, eq), &role))
    return std::nullopt;
  return std::pair{role, v.substr(eq + 1)};
}

CLI::Validator end_effector() {
  return valid_if([](const std::string& v) { return parse_ee(v).has_value(); },
                  "ROLE=JOINT with ROLE one of head, front-left, front-right, hind-left, hind-right or tail");
}

void add_ee_map(const std::vector<std::string>& values, retarget::SideOptions* side) {
  for (const std::string& v : values) side->ee_map.push_back(*parse_ee(v));  // validated by end_effector()
}

}  // namespace

void declare_pairing_options(CLI::App& cli, PairingArgs* args) {
  cli.add_option("--source-drop", args->source_drop, "source joints to drop (with their subtrees)")->type_name("J");
  cli.add_option("--target-drop", args->target_drop, "target joints to drop (with their subtrees)")->type_name("J");
  // One ROLE=JOINT per occurrence: the word after it is the next argument, not another map.
  cli.add_option("--source-ee", args->source_ee, "the source chain of ROLE ends at JOINT (repeatable)")
      ->type_name("ROLE=JOINT")->allow_extra_args(false)->check(end_effector());
  cli.add_option("--target-ee", args->target_ee, "the target chain of ROLE ends at JOINT (repeatable)")
      ->type_name("ROLE=JOINT")->allow_extra_args(false)->check(end_effector());
}

retarget::PairingOptions pairing_options(const PairingArgs& args) {
  retarget::PairingOptions out;
  out.source.drop_joints = args.source_drop;
  out.target.drop_joints = args.target_drop;
  add_ee_map(args.source_ee, &out.source);
  add_ee_map(args.target_ee, &out.target);
  return out;
}

}  // namespace p2m::app
