// The pairing options `p2m train` and `p2m pair` share: their specs and their parsing.
#pragma once

#include <vector>

#include "app/args.h"
#include "retarget/pairing.h"

namespace p2m::app {

// --source-drop, --target-drop, --source-ee ROLE=J, --target-ee ROLE=J.
std::vector<OptionSpec> pairing_option_specs();
Status parse_pairing_options(const Args& args, retarget::PairingOptions* out);

}  // namespace p2m::app
