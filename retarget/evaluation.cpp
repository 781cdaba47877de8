// Metrics of a model on one clip, computed on the reduced skeletons at the training rate.
#include "retarget/evaluation.h"

#include <algorithm>

#include "engine/analysis.h"

namespace p2m::retarget {

PoseSet model_pose_set(const Trainer& model) {
  std::vector<PoseSet> sets;
  const engine::Skeleton& sk = model.pairing().target.reduced.skeleton;
  for (const engine::Motion& m : model.target_pose_motions())
    sets.push_back(root_relative_poses(sk, m, model.pairing().target.height));
  return concat(sets);
}

Result<ClipMetrics> evaluate_clip(const Trainer& model, const engine::Clip& clip, const PoseSet& target_poses,
                                  double epsilon, bool cleanup) {
  auto d = model.retarget_detailed(clip, cleanup);
  if (!d) return d.status();
  const Pairing& p = model.pairing();
  const engine::Skeleton& ssk = p.source.reduced.skeleton;
  const engine::Skeleton& tsk = p.target.reduced.skeleton;
  const double fps = model.train_config().fps, eps = model.train_config().contact_epsilon;
  ClipMetrics m;
  m.name = clip.source.empty() ? clip.name : clip.source;
  m.frames = d->target_reduced.frame_count();
  const PositionTrack target = world_track(tsk, d->target_reduced);
  m.jitter = mean_jitter(target, p.target.height);
  const JitterSplit split = jitter_split(target, p.target.height);
  m.jitter_root = split.root;
  m.jitter_root_relative = split.root_relative;
  m.source_jitter = mean_jitter(world_track(ssk, d->source_reduced), p.source.height);
  const auto source_labels = engine::foot_contacts(ssk, d->source_reduced, p.source.feet, p.source.height, eps, fps);
  const auto target_labels = engine::foot_contacts(tsk, d->target_reduced, p.target.feet, p.target.height, eps, fps);
  m.contact_consistency = contact_consistency(source_labels, target_labels);
  m.foot_slide = foot_sliding(target, p.target.feet, source_labels, p.target.height, engine::up_index(p.target.up));
  m.epsilons = kPoseEpsilons;
  if (std::find(m.epsilons.begin(), m.epsilons.end(), epsilon) == m.epsilons.end()) m.epsilons.push_back(epsilon);
  std::sort(m.epsilons.begin(), m.epsilons.end());
  const PoseSet retargeted = root_relative_poses(tsk, d->target_reduced, p.target.height);
  const PrecisionRecall pr = precision_recall(retargeted, target_poses, m.epsilons);
  m.precision_curve = pr.precision;
  m.recall_curve = pr.recall;
  const size_t k = std::find(m.epsilons.begin(), m.epsilons.end(), epsilon) - m.epsilons.begin();
  m.precision = pr.precision[k];
  m.recall = pr.recall[k];
  return m;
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
    m.jitter += c.jitter / n;
    m.source_jitter += c.source_jitter / n;
    m.jitter_root += c.jitter_root / n;
    m.jitter_root_relative += c.jitter_root_relative / n;
    m.contact_consistency += c.contact_consistency / n;
    m.foot_slide += c.foot_slide / n;
    m.precision += c.precision / n;
    m.recall += c.recall / n;
    for (size_t i = 0; i < m.epsilons.size() && i < c.precision_curve.size(); ++i) {
      m.precision_curve[i] += c.precision_curve[i] / n;
      m.recall_curve[i] += c.recall_curve[i] / n;
    }
  }
  return m;
}

}  // namespace p2m::retarget
