// BVH writer: turns a Skeleton + Motion into BVH text that engine/bvh_reader.h and Blender's
// importer read back to the same hierarchy and world positions.
#pragma once

#include <string>

#include "engine/motion.h"
#include "engine/skeleton.h"
#include "engine/status.h"

namespace p2m::engine {

// What is written (see bvh_writer.cpp for the reasons):
// - Joints in depth-first order, children in index order, so a skeleton read from BVH keeps
//   its joint indices. Tabs for indentation, '\n' line ends.
// - A joint's channel layout and rotation order are kept when they are complete triples that
//   can express its motion. A joint without channels (glTF) gets `Zrotation Xrotation
//   Yrotation`, preceded by `Xposition Yposition Zposition` on the root and on any joint whose
//   translation leaves its rest offset in some frame (beyond 1e-9 of the skeleton's scale).
//   One or two position (rotation) channels are completed to three, present ones first, since
//   Blender's importer reads a missing position as 0 and rejects partial rotations; a joint
//   whose motion needs positions or rotations it has no channels for gets them added.
// - End Sites (leaves flagged end_site) are written as `End Site` with their rest offset; other
//   leaves (glTF) as a JOINT with channels and no body: BVH readers, Blender's and ours included,
//   accept a childless JOINT, and an added zero End Site would change the joint count on reading.
// - Angles from to_euler_deg_near (continuous curves), numbers with 9 significant digits
//   (exact to ~1e-9 relative, also near gimbal lock), the frame time to the last bit.
// - Names are written as they are, except control characters and a trailing '{' (which a
//   reader would take for a brace) become '_'; empty or clashing names get a numbered suffix.
std::string write_bvh_string(const Skeleton& skeleton, const Motion& motion);  // never fails on a valid pair

// Writes through a temporary file in the same folder renamed into place: no partial file.
Status write_bvh_file(const std::string& path, const Skeleton& skeleton, const Motion& motion);

}  // namespace p2m::engine
