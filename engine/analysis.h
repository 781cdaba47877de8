// Skeleton and motion analysis: chains, end-effectors, feet, chain lengths, height, up axis,
// units, foot contact labels (METHOD.md section 4) and the root trajectory.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/clip.h"
#include "engine/math.h"

namespace p2m::engine {

enum class UpAxis { Y, Z };

// A chain of joints from a start joint (the root or a joint of degree > 2, exclusive) down to
// a leaf or the next branching joint (inclusive). Joint indices in parent-to-child order.
struct Chain {
  int start = 0;              // the joint the chain hangs from
  std::vector<int> joints;    // members, parent to child
  bool ends_at_leaf = false;
};

struct SkeletonAnalysis {
  UpAxis up = UpAxis::Y;
  std::vector<Chain> chains;
  std::vector<int> end_effectors;       // leaves
  std::vector<int> feet;                // end-effectors touching the ground in the reference pose
  std::vector<double> chain_length;     // per joint: bone lengths from the root (h_e)
  double height = 0;                    // H = h(foot) + h(head-like end-effector)
  double rest_extent = 0;               // largest dimension of the reference pose bounding box
  std::string units_guess;              // "cm", "m", "mm", "in" or "unknown"
  double metres_per_unit = 1.0;
};

// The reference pose is the motion's first frame (the rest pose when `motion` has no frames).
// `known_up`: the file format fixes the up axis (glTF is +Y up), so it is not guessed.
SkeletonAnalysis analyze_skeleton(const Skeleton& skeleton, const Motion& motion, std::optional<UpAxis> known_up = std::nullopt);

// Contact labels, [frame * feet.size() + k]: 1 when ||e_t - e_{t-1}|| / H < epsilon (c_0 = 0).
// `epsilon` is per frame at `rate_fps`; clips at other rates are judged per 1/rate_fps seconds.
constexpr double kContactEpsilon = 0.003;
std::vector<unsigned char> foot_contacts(const Skeleton& skeleton, const Motion& motion,
                                         const std::vector<int>& feet, double height,
                                         double epsilon = kContactEpsilon, double rate_fps = 30.0);

// Root position per frame projected on the ground plane (up component set to 0).
std::vector<Vec3> root_trajectory(const Motion& motion, UpAxis up);

inline int up_index(UpAxis up) { return up == UpAxis::Y ? 1 : 2; }

}  // namespace p2m::engine
