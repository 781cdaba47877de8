// Parsing of the pairing overrides shared by `p2m train` and `p2m pair`.
#include "app/cli_pairing_options.h"

namespace p2m::app {

namespace {

Status parse_ee_map(const Args& a, const std::string& option, retarget::SideOptions* side) {
  for (const std::string& v : a.all(option)) {
    const size_t eq = v.find('=');
    retarget::Role role{};
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size() || !retarget::role_from_name(v.substr(0, eq), &role))
      return Status::error(format_error(option, 0, "expected ROLE=JOINT with ROLE one of head, front-left, front-right, "
                                        "hind-left, hind-right, tail", "ROLE=JOINT", "'" + v + "'"));
    side->ee_map.emplace_back(role, v.substr(eq + 1));
  }
  return Status::ok();
}

}  // namespace

std::vector<OptionSpec> pairing_option_specs() {
  return {
      {"--source-drop", true, true, true, "source joints to drop (with their subtrees)"},
      {"--target-drop", true, true, true, "target joints to drop (with their subtrees)"},
      {"--source-ee", true, true, false, "ROLE=JOINT: the source chain of ROLE ends at JOINT"},
      {"--target-ee", true, true, false, "ROLE=JOINT: the target chain of ROLE ends at JOINT"},
  };
}

Status parse_pairing_options(const Args& args, retarget::PairingOptions* out) {
  out->source.drop_joints = args.all("--source-drop");
  out->target.drop_joints = args.all("--target-drop");
  if (auto s = parse_ee_map(args, "--source-ee", &out->source); !s) return s;
  return parse_ee_map(args, "--target-ee", &out->target);
}

}  // namespace p2m::app
