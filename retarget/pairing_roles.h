// Internal to pairing: what the structure analysis of one side finds (pairing_roles.cpp), from
// which pairing.cpp builds the reduced skeleton. Not part of the library's API.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "retarget/pairing.h"

namespace p2m::retarget::detail {

constexpr Role kAllRoles[] = {Role::kSpine,    Role::kHead,      Role::kFrontLeft, Role::kFrontRight,
                              Role::kHindLeft, Role::kHindRight, Role::kTail};

// What one side's structure analysis finds, in ORIGINAL joint indices.
struct SideRaw {
  int root = 0;
  std::vector<int> spine;                  // spine child .. chest, may be empty
  std::map<Role, std::vector<int>> limbs;  // every non-spine role found, top to end
  bool front_on_ground = false;
  engine::UpAxis up = engine::UpAxis::Y;
};

// Roles of one side's chains from its structure and reference pose (the first frame of
// `motion`, and up to 100 sampled frames for the ground and the feet).
Result<SideRaw> analyse_side(const engine::Skeleton& sk, const engine::Motion& motion, const SideOptions& opt,
                             const std::string& name);

}  // namespace p2m::retarget::detail
