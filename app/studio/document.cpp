// Loading documents: any load or analysis error comes back as a Status for the log panel.
#include "app/studio/document.h"

#include "engine/clip_io.h"

namespace p2m::studio {

Result<ClipView> make_clip_view(std::shared_ptr<const engine::Clip> clip) {
  if (!clip) return Status::error(format_error("studio", 0, "no clip"));
  if (clip->motion.frame_count() < 1)
    return Status::error(format_error(clip->source, 0, "nothing to show", "at least one frame", "0 frames"));
  ClipView v;
  v.analysis = engine::analyze_clip(*clip);
  v.contacts = engine::foot_contacts(clip->skeleton, clip->motion, v.analysis.feet, v.analysis.height);
  auto track = render::make_clip_track(*clip, v.analysis, v.contacts, render::DisplayScale::kCommonHeight);
  if (!track) return track.status();
  v.track = std::move(*track);
  v.track.name = clip->name.empty() ? clip->source : clip->name;
  v.clip = std::move(clip);
  return v;
}

Result<SourceDocument> load_source_document(const std::string& path, LoadProgress* progress) {
  engine::LoadOptions options;
  if (progress) options.progress = &progress->read;
  auto clip = engine::load_clip(path, options);
  if (!clip) return clip.status();
  if (progress) progress->analyzing = true;
  auto view = make_clip_view(std::make_shared<const engine::Clip>(std::move(*clip)));
  if (!view) return view.status();
  SourceDocument d;
  d.path = path;
  d.view = std::move(*view);
  return d;
}

Result<TargetDocument> load_target_document(const std::string& path, LoadProgress* progress) {
  engine::LoadOptions options;
  if (progress) options.progress = &progress->read;
  auto poses = engine::load_pose_sources(path, options);
  if (!poses) return poses.status();
  if (progress) progress->analyzing = true;
  if (poses->empty()) return Status::error(format_error(path, 0, "no poses", "at least one pose", "none"));
  TargetDocument d;
  d.path = path;
  d.poses = std::move(*poses);
  auto view = make_clip_view(std::make_shared<const engine::Clip>(d.poses.front()));
  if (!view) return view.status();
  d.view = std::move(*view);
  return d;
}

}  // namespace p2m::studio
