// Building the strips: contacts are recomputed per named foot, so both sides use the same rule
// (engine::foot_contacts) whichever feet the automatic analysis picked.
#include "app/studio/contact_strips.h"

#include "engine/analysis.h"

namespace p2m::studio {

int ContactStrips::disagreements(int row) const {
  if (row < 0 || row >= static_cast<int>(target.size()) || target[row].empty()) return 0;
  int n = 0;
  for (int f = 0; f < frames; ++f) n += source[row][f] != target[row][f];
  return n;
}

namespace {

std::vector<unsigned char> contacts_of(const ClipView& v, int joint) {
  if (joint < 0) return {};
  return engine::foot_contacts(v.clip->skeleton, v.clip->motion, {joint}, v.analysis.height);
}

// Resamples per-frame labels of `v` at the times of `frames` frames at `fps`.
std::vector<unsigned char> at_source_times(const ClipView& v, const std::vector<unsigned char>& labels, int frames, double fps) {
  std::vector<unsigned char> out(static_cast<size_t>(frames), 0);
  if (labels.empty()) return out;
  for (int f = 0; f < frames; ++f) out[f] = labels[static_cast<size_t>(frame_of(v, f / fps))];
  return out;
}

}  // namespace

ContactStrips build_contact_strips(const ClipView& source, const ClipView* target, const std::vector<Correspondence>* feet) {
  ContactStrips s;
  s.frames = source.clip->motion.frame_count();
  const double fps = source.clip->motion.fps();
  std::vector<int> source_joints, target_joints;
  if (feet && !feet->empty()) {
    for (const Correspondence& c : *feet) {
      s.labels.push_back(c.role);
      source_joints.push_back(source.clip->skeleton.find(c.source_joint));
      target_joints.push_back(target ? target->clip->skeleton.find(c.target_joint) : -1);
    }
  } else {
    for (size_t k = 0; k < source.analysis.feet.size(); ++k) {
      const int j = source.analysis.feet[k];
      s.labels.push_back(source.clip->skeleton.name(j));
      source_joints.push_back(j);
      target_joints.push_back(target && k < target->analysis.feet.size() ? target->analysis.feet[k] : -1);
    }
  }
  for (size_t r = 0; r < source_joints.size(); ++r) {
    std::vector<unsigned char> src = contacts_of(source, source_joints[r]);
    if (src.empty()) src.assign(static_cast<size_t>(s.frames), 0);
    s.source.push_back(std::move(src));
    if (target && target_joints[r] >= 0)
      s.target.push_back(at_source_times(*target, contacts_of(*target, target_joints[r]), s.frames, fps));
    else
      s.target.emplace_back();
  }
  return s;
}

}  // namespace p2m::studio
