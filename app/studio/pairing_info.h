// The pairing of the source and target skeletons as the studio shows it: chains with roles,
// dropped joints and end-effector/foot correspondence by joint name (retarget/pairing.h).
#pragma once

#include <string>
#include <vector>

#include "app/studio/training_session.h"
#include "engine/clip.h"
#include "engine/status.h"
#include "retarget/pairing.h"

namespace p2m::studio {

struct PairedChain {
  std::string role;
  std::vector<std::string> joints;
};

struct PairingSide {
  std::vector<PairedChain> chains;
  std::vector<std::string> dropped;
  std::vector<std::string> joints;  // the file's own joints: candidates for an end-effector override
  double height = 0, leg_length = 0;
};

struct Correspondence {
  std::string role;
  std::string source_joint, target_joint;
};

struct PairingInfo {
  PairingSide source, target;
  std::vector<Correspondence> end_effectors;  // feet first
  std::vector<Correspondence> feet;
  int final_slots = 0;
  std::string description;
};

// The edits as the pairing's options (drops and end-effector overrides per side).
retarget::PairingOptions pairing_options(const PairingEdits& edits);

// Pairs the source clip with all the target's pose sources (each side judged over all its files,
// as training does); the edits drop joints by name.
Result<PairingInfo> compute_pairing(const engine::Clip& source, const std::vector<engine::Clip>& target_poses,
                                    const PairingEdits& edits);

}  // namespace p2m::studio
