// Motion: an immutable clip of local joint transforms sampled at a fixed frame time.
// Every joint has a local translation per frame (its rest offset unless the file animates it)
// and a local rotation per frame, so forward kinematics needs no special cases.
#pragma once

#include <vector>

#include "engine/math.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::engine {

constexpr int kMaxFrames = 1 << 20;

struct MotionDesc {
  double frame_time_s = 1.0 / 30.0;
  int frame_count = 0;
  int joint_count = 0;
  std::vector<Vec3> local_translations;  // [frame * joint_count + joint]
  std::vector<Quat> local_rotations;     // [frame * joint_count + joint]
};

class Motion {
 public:
  Motion() = default;
  // Checks the frame time, sizes against the skeleton, and that every number is finite.
  static Result<Motion> build(MotionDesc desc, const Skeleton& skeleton, const std::string& source = "motion");
  // One frame holding the skeleton's rest pose.
  static Motion rest_pose(const Skeleton& skeleton, double frame_time_s = 1.0 / 30.0);

  double frame_time_s() const { return d_.frame_time_s; }
  double fps() const { return 1.0 / d_.frame_time_s; }
  int frame_count() const { return d_.frame_count; }
  int joint_count() const { return d_.joint_count; }
  Vec3 translation(int frame, int joint) const { return d_.local_translations[index(frame, joint)]; }
  Quat rotation(int frame, int joint) const { return d_.local_rotations[index(frame, joint)]; }
  Vec3 root_translation(int frame) const { return translation(frame, 0); }
  const Vec3* frame_translations(int frame) const { return &d_.local_translations[index(frame, 0)]; }
  const Quat* frame_rotations(int frame) const { return &d_.local_rotations[index(frame, 0)]; }
  const MotionDesc& desc() const { return d_; }

 private:
  size_t index(int frame, int joint) const {
    return static_cast<size_t>(frame) * static_cast<size_t>(d_.joint_count) + static_cast<size_t>(joint);
  }
  MotionDesc d_;
};

}  // namespace p2m::engine
