// Validation of a MotionDesc into an immutable Motion.
#include "engine/motion.h"

#include <cmath>

namespace p2m::engine {

Result<Motion> Motion::build(MotionDesc d, const Skeleton& sk, const std::string& source) {
  auto fail = [&](const std::string& what, const std::string& expected, const std::string& found) {
    return Result<Motion>(Status::error(format_error(source, 0, what, expected, found)));
  };
  if (!(d.frame_time_s > 0) || !std::isfinite(d.frame_time_s))
    return fail("bad frame time", "a finite time > 0 s", std::to_string(d.frame_time_s));
  if (d.joint_count != sk.joint_count())
    return fail("motion joint count differs from its skeleton", std::to_string(sk.joint_count()),
                std::to_string(d.joint_count));
  if (d.frame_count < 1 || d.frame_count > kMaxFrames)
    return fail("bad frame count", "1.." + std::to_string(kMaxFrames), std::to_string(d.frame_count));
  const size_t n = static_cast<size_t>(d.frame_count) * static_cast<size_t>(d.joint_count);
  if (d.local_translations.size() != n || d.local_rotations.size() != n)
    return fail("motion arrays have the wrong size", std::to_string(n) + " entries",
                std::to_string(d.local_translations.size()) + "/" + std::to_string(d.local_rotations.size()));
  for (size_t i = 0; i < n; ++i) {
    if (!is_finite(d.local_translations[i]) || !is_finite(d.local_rotations[i])) {
      const size_t f = i / d.joint_count, j = i % d.joint_count;
      return fail("non-finite value at frame " + std::to_string(f) + ", joint '" + sk.name(static_cast<int>(j)) + "'",
                  "finite numbers", "NaN/Inf");
    }
    d.local_rotations[i] = normalize(d.local_rotations[i]);
  }
  Motion m;
  m.d_ = std::move(d);
  return m;
}

Motion Motion::rest_pose(const Skeleton& sk, double frame_time_s) {
  Motion m;
  m.d_.frame_time_s = frame_time_s;
  m.d_.frame_count = 1;
  m.d_.joint_count = sk.joint_count();
  for (int j = 0; j < sk.joint_count(); ++j) {
    m.d_.local_translations.push_back(sk.rest_offset(j));
    m.d_.local_rotations.push_back(sk.rest_rotation(j));
  }
  return m;
}

}  // namespace p2m::engine
