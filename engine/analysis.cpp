// Foot contacts and root trajectories; one file's skeleton analysis through analyze_side.
#include "engine/analysis.h"

#include <algorithm>
#include <cmath>

#include "engine/kinematics.h"

namespace p2m::engine {

SkeletonAnalysis analyze_skeleton(const Skeleton& sk, const Motion& motion, const std::string& file,
                                  std::optional<UpAxis> known_up) {
  auto a = analyze_side({SideFile{&sk, &motion, file, known_up}});
  // One file without overrides cannot fail: its skeleton is its own, nothing names a joint.
  return a ? std::move(*a) : SkeletonAnalysis{};
}

SkeletonAnalysis analyze_clip(const Clip& clip) {
  return analyze_skeleton(clip.skeleton, clip.motion, clip.source.empty() ? clip.name : clip.source, clip.up);
}

std::vector<unsigned char> foot_contacts(const Skeleton& sk, const Motion& m, const std::vector<int>& feet,
                                         double height, double epsilon, double rate_fps) {
  const int nf = m.frame_count();
  const size_t k = feet.size();
  std::vector<unsigned char> c(static_cast<size_t>(nf) * k, 0);
  if (nf == 0 || k == 0 || !(height > 0)) return c;
  // Displacement per frame, rescaled to displacement per 1/rate_fps seconds.
  const double per_rate_frame = m.fps() / rate_fps;
  std::vector<Vec3> prev(k);
  for (int f = 0; f < nf; ++f) {
    const WorldPose p = world_pose(sk, m, f);
    for (size_t i = 0; i < k; ++i) {
      const Vec3 e = p.positions[feet[i]];
      if (f > 0 && length(e - prev[i]) * per_rate_frame / height < epsilon) c[static_cast<size_t>(f) * k + i] = 1;
      prev[i] = e;
    }
  }
  return c;
}

std::vector<Vec3> root_trajectory(const Motion& m, UpAxis up) {
  std::vector<Vec3> out(m.frame_count());
  for (int f = 0; f < m.frame_count(); ++f) {
    out[f] = m.root_translation(f);
    out[f][up_index(up)] = 0;
  }
  return out;
}

}  // namespace p2m::engine
