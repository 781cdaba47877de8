// Files open in the studio: the source clip and the target pose set, each with its analysis
// (feet, height, contacts) and its display track, loaded once and then immutable.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "engine/analysis.h"
#include "engine/clip.h"
#include "engine/render/scene_builder.h"
#include "engine/status.h"

namespace p2m::studio {

struct ClipView {  // one clip ready to show: analysis, contact labels and display track
  std::shared_ptr<const engine::Clip> clip;
  engine::SkeletonAnalysis analysis;
  std::vector<unsigned char> contacts;  // [frame * analysis.feet.size() + k]
  render::ClipTrack track;
};

Result<ClipView> make_clip_view(std::shared_ptr<const engine::Clip> clip);

struct SourceDocument {
  std::string path;
  ClipView view;
};

struct TargetDocument {
  std::string path;
  std::vector<engine::Clip> poses;  // every pose source of the file (BVH: one clip; glTF: per animation + rest)
  ClipView view;                    // what the target viewport shows without a preview: poses[0]
};

// How far a load on another thread has come, for a loading bar: the reader's fraction of rows
// (BVH; glTF reads in one go), then the analysis and display track (FK over every frame).
struct LoadProgress {
  std::atomic<float> read{0};
  std::atomic<bool> analyzing{false};
  float fraction() const {
    return analyzing.load(std::memory_order_relaxed) ? 0.85f : 0.7f * read.load(std::memory_order_relaxed);
  }
};

Result<SourceDocument> load_source_document(const std::string& path, LoadProgress* progress = nullptr);
Result<TargetDocument> load_target_document(const std::string& path, LoadProgress* progress = nullptr);

// The frame of a clip at a time, for clips with no frames too.
inline int frame_of(const ClipView& v, double time_s) { return v.track.frame_count > 0 ? render::frame_at_time(v.track, time_s) : 0; }

}  // namespace p2m::studio
