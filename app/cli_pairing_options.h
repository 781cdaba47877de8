// The pairing options `p2m train` and `p2m pair` share: declared once, read into PairingOptions.
#pragma once

#include <string>
#include <vector>

#include "retarget/pairing.h"

namespace CLI {
class App;
}

namespace p2m::app {

struct PairingArgs {
  std::vector<std::string> source_drop, target_drop;  // joint names
  std::vector<std::string> source_ee, target_ee;      // ROLE=JOINT, checked when parsed
};

// --source-drop J..., --target-drop J..., --source-ee ROLE=J, --target-ee ROLE=J (repeatable).
void declare_pairing_options(CLI::App& cli, PairingArgs* args);
retarget::PairingOptions pairing_options(const PairingArgs& args);

}  // namespace p2m::app
