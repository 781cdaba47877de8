// The reference's skeletons (shared/bench/p2m_reference.py), for tests and benchmarks that must
// run its exact configuration. The last joint of each is the appended root-velocity node.
#pragma once

#include <vector>

namespace p2m::test {

// MANN dog: 27 joints (21 + 6 End Sites), index 27 the velocity node.
inline const std::vector<int> kDogParents = {-1, 0, 1, 2,  3,  4, 3,  6,  7,  8,  9, 3,  11, 12,
                                             13, 14, 0, 16, 17, 18, 0, 20, 21, 22, 0, 24, 25, 0};
// T.rex-like target: hips, 4 spine, neck, 2 head, 2 x (4 leg), 2 x (3 arm), 5 tail, + velocity.
inline const std::vector<int> kTrexParents = {-1, 0,  1,  2,  3, 4,  5,  6,  3, 8,  9,  10, 3,  12, 13,
                                              14, 0,  16, 17, 18, 0, 20, 21, 22, 0, 24, 25, 26, 0};

}  // namespace p2m::test
