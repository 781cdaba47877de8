// Metrics of a model on one clip, computed on the written clip (the target's original skeleton) at the
// training rate; the source side on the source's reduced skeleton, as the model reads it.
#include "retarget/evaluation.h"

#include <algorithm>

#include "engine/analysis.h"
#include "retarget/dataset.h"

namespace p2m::retarget {

PoseSet model_pose_set(const Model& model) {
  std::vector<PoseSet> sets;
  const engine::Skeleton& sk = model.pairing().target.reduced.skeleton;
  for (const engine::Motion& m : model.target_pose_motions())
    sets.push_back(root_relative_poses(sk, m, model.pairing().target.height));
  return concat(sets);
}

Result<ClipMetrics> evaluate_written(const Model& model, const engine::Clip& source_clip, const engine::Clip& written,
                                     const PoseSet& target_poses, double epsilon) {
  if (auto s = check_same_skeleton(model.source_skeleton(), source_clip, "the model's source skeleton"); !s) return s;
  if (auto s = check_same_skeleton(model.target_skeleton(), written, "the model's target skeleton"); !s) return s;
  const Pairing& p = model.pairing();
  const double fps = model.spec().train.fps, eps = model.spec().train.contact_epsilon;
  if (auto s = check_resampled_length(source_clip, fps); !s) return s;
  const engine::Skeleton& ssk = p.source.reduced.skeleton;
  const engine::Motion source = reduce_and_resample(p.source.reduced, model.source_skeleton(), source_clip.motion, fps);
  const engine::Motion& target = written.motion;
  const std::string name = written.source.empty() ? written.name : written.source;
  if (target.frame_count() != source.frame_count())
    return Status::error(format_error(name, 0, "the retargeted clip does not match its source's length",
                                      std::to_string(source.frame_count()) + " frames at " + std::to_string(fps) + " fps",
                                      std::to_string(target.frame_count())));
  const engine::Skeleton& tsk = model.target_skeleton();
  const std::vector<int> target_feet = p.target.file_feet();  // the written skeleton's joints of the reduced feet
  ClipMetrics m;
  m.name = source_clip.source.empty() ? source_clip.name : source_clip.source;
  m.frames = target.frame_count();
  const PositionTrack track = world_track(tsk, target);
  const double h = p.target.height;
  const int up = engine::up_index(p.target.up);
  m.jitter = mean_jitter(track, h);
  const JitterSplit split = jitter_split(track, h);
  m.jitter_root = split.root;
  m.jitter_root_relative = split.root_relative;
  const PositionTrack source_track = world_track(ssk, source);
  m.source_jitter = mean_jitter(source_track, p.source.height);
  const auto source_labels = engine::foot_contacts(ssk, source, p.source.feet, p.source.height, eps, fps);
  const auto target_labels = engine::foot_contacts(tsk, target, target_feet, h, eps, fps);
  m.contact_consistency = contact_consistency(source_labels, target_labels);
  m.foot_slide = foot_sliding(track, target_feet, source_labels, h, up);
  m.source_foot_slide = foot_sliding(source_track, p.source.feet, source_labels, p.source.height,
                                     engine::up_index(kReducedUp));  // reduced: canonical, Y-up
  // Each foot against where the target's poses plant it: the ground plus its sole (Model::target_soles).
  const std::vector<double> soles = model.target_soles();
  std::vector<double> foot_grounds(target_feet.size(), model.target_ground());
  for (size_t k = 0; k < foot_grounds.size() && k < soles.size(); ++k) foot_grounds[k] += soles[k];
  const GroundMetrics g = ground_metrics(track, target_feet, source_labels, foot_grounds, h, up, kPenetrationTolerance);
  // The feet against their grounds, every other joint but the toes against the target's floor (at or below
  // its ground: where its own poses put their lowest joint), so it never reads less than `penetration`.
  std::vector<JointsAbove> above{{joints_not_below_feet(tsk, target_feet), model.target_floor()}};
  for (size_t k = 0; k < target_feet.size(); ++k) above.push_back({{target_feet[k]}, foot_grounds[k]});
  m.body_penetration = share_below(track, above, h, up, kPenetrationTolerance);
  m.contact_height = g.contact_height;
  m.penetration = g.penetration;
  m.source_contact = g.source_contact;
  m.contact_entries = g.contact_entries;
  m.epsilons = kPoseEpsilons;
  if (std::find(m.epsilons.begin(), m.epsilons.end(), epsilon) == m.epsilons.end()) m.epsilons.push_back(epsilon);
  std::sort(m.epsilons.begin(), m.epsilons.end());
  // The poses as a reader of the written file sees them on the reduced skeleton the pose set uses.
  const engine::Motion reduced = reduce_motion(p.target.reduced, tsk, target);
  const PoseSet retargeted = root_relative_poses(p.target.reduced.skeleton, reduced, h);
  const PrecisionRecall pr = precision_recall(retargeted, target_poses, m.epsilons);
  m.precision_curve = pr.precision;
  m.recall_curve = pr.recall;
  const size_t k = std::find(m.epsilons.begin(), m.epsilons.end(), epsilon) - m.epsilons.begin();
  m.precision = pr.precision[k];
  m.recall = pr.recall[k];
  return m;
}

Result<ClipMetrics> evaluate_clip(const Model& model, const engine::Clip& clip, const PoseSet& target_poses,
                                  double epsilon, RetargetOptions options) {
  auto written = model.retarget(clip, options);
  if (!written) return written.status();
  return evaluate_written(model, clip, *written, target_poses, epsilon);
}

ClipMetrics mean_metrics(const std::vector<ClipMetrics>& clips) {
  ClipMetrics m;
  m.name = "mean";
  if (clips.empty()) return m;
  const double n = static_cast<double>(clips.size());
  m.epsilons = clips.front().epsilons;
  m.precision_curve.assign(m.epsilons.size(), 0.0);
  m.recall_curve.assign(m.epsilons.size(), 0.0);
  for (const ClipMetrics& c : clips) {
    m.frames += c.frames;
    m.contact_entries += c.contact_entries;
    for (auto field : {&ClipMetrics::jitter, &ClipMetrics::source_jitter, &ClipMetrics::jitter_root,
                       &ClipMetrics::jitter_root_relative, &ClipMetrics::contact_consistency, &ClipMetrics::foot_slide,
                       &ClipMetrics::source_foot_slide, &ClipMetrics::contact_height, &ClipMetrics::penetration,
                       &ClipMetrics::body_penetration, &ClipMetrics::source_contact, &ClipMetrics::precision, &ClipMetrics::recall})
      m.*field += c.*field / n;
    for (size_t i = 0; i < m.epsilons.size() && i < c.precision_curve.size(); ++i) {
      m.precision_curve[i] += c.precision_curve[i] / n;
      m.recall_curve[i] += c.recall_curve[i] / n;
    }
  }
  return m;
}

ContactWeighted contact_weighted(const std::vector<ClipMetrics>& clips) {
  ContactWeighted w;
  double total = 0;
  for (const ClipMetrics& c : clips) total += c.contact_entries;
  if (total <= 0) return w;
  for (const ClipMetrics& c : clips) {
    const double k = c.contact_entries / total;
    w.contact_consistency += k * c.contact_consistency;
    w.foot_slide += k * c.foot_slide;
    w.source_foot_slide += k * c.source_foot_slide;
    w.contact_height += k * c.contact_height;
  }
  return w;
}

}  // namespace p2m::retarget
