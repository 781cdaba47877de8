// Motion analysis: foot contact labels (docs/method.md §5) and the root trajectory; the
// skeleton's chains, feet, height, axes and units come from engine/side_analysis.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/clip.h"
#include "engine/math.h"
#include "engine/side_analysis.h"

namespace p2m::engine {

// The analysis of one file on its own (engine/side_analysis.h has the rules); the pairing
// analyzes each side over all its files together.
using SkeletonAnalysis = SideAnalysis;
// `known_up`: the file format fixes the up axis (glTF is +Y up), so it is not guessed.
SkeletonAnalysis analyze_skeleton(const Skeleton& skeleton, const Motion& motion, const std::string& file = "clip",
                                  std::optional<UpAxis> known_up = std::nullopt);
// A clip's analysis, taking the up axis the clip states (Clip::up) and naming it by its file (else its name).
SkeletonAnalysis analyze_clip(const Clip& clip);

// Contact labels, [frame * feet.size() + k]: 1 when ||e_t - e_{t-1}|| / H < epsilon (c_0 = 0).
// `epsilon` is per frame at `rate_fps`; clips at other rates are judged per 1/rate_fps seconds.
constexpr double kContactEpsilon = 0.003;
std::vector<unsigned char> foot_contacts(const Skeleton& skeleton, const Motion& motion,
                                         const std::vector<int>& feet, double height,
                                         double epsilon = kContactEpsilon, double rate_fps = 30.0);

// Root position per frame projected on the ground plane (up component set to 0).
std::vector<Vec3> root_trajectory(const Motion& motion, UpAxis up);

}  // namespace p2m::engine
