// The studio's model: open documents, pairing, playback, the training session, the preview and
// the log. No UI and no GL here; panels read it and call its actions, tests drive it directly.
#pragma once

#include <future>
#include <memory>
#include <optional>
#include <string>

#include "app/studio/contact_strips.h"
#include "app/studio/document.h"
#include "app/studio/file_load.h"
#include "app/studio/log.h"
#include "app/studio/pairing_info.h"
#include "app/studio/playback.h"
#include "app/studio/settings.h"
#include "app/studio/training_session.h"
#include "engine/render/camera.h"

namespace p2m::studio {

enum class Side { kSource, kTarget };

class Studio {
 public:
  explicit Studio(Settings settings);

  // Actions (errors go to the log and return false; the studio keeps its previous state).
  // open_* load on the calling thread (scripted runs, tests); the UI uses request_open.
  bool open_source(const std::string& path);
  bool open_target(const std::string& path);
  // Loads on a worker thread; update() applies the document once it is read (a newer request
  // for the same side wins). The UI shows loads() with their progress meanwhile.
  void request_open(Side side, const std::string& path);
  // A file dropped on the window at horizontal fraction x_frac: the left half opens a source.
  void open_dropped(const std::string& path, float x_frac);
  bool loading() const { return !loads_.empty(); }
  void finish_loads();  // waits for every pending load and applies it (scripted runs, tests)
  // A training preview is being turned into a view (FK, analysis, track) on a worker thread.
  bool preview_pending() const { return preview_job_.valid(); }
  const std::vector<std::unique_ptr<FileLoad>>& loads() const { return loads_; }
  int failed_loads() const { return failed_loads_; }
  // Starts training once every pending load is applied (the window's start-up files).
  bool train_when_loaded = false;
  void set_pairing_edits(const PairingEdits& edits);
  bool start_training();
  bool export_retargeted(const std::string& path);
  bool save_model(const std::string& path);
  bool load_model(const std::string& path);

  // Once per UI frame: playback clock, training snapshots, preview and strips.
  void update(double dt_s);
  void shutdown();  // stops and joins the training worker

  int threads_for_training() const;  // the setting, or every core (the UI thread sleeps between frames)

  Settings settings;
  Log log;
  Playback playback;
  TrainingSession training;
  std::optional<SourceDocument> source;
  std::optional<TargetDocument> target;
  std::optional<PairingInfo> pairing;
  std::string pairing_error;
  PairingEdits pairing_edits;
  std::optional<ClipView> preview;  // the trainer's latest retarget of the source
  ContactStrips strips;
  // Viewport cameras; a flag asks the viewport to frame its content (after a load).
  render::Camera camera[2];
  bool frame_camera[2] = {true, true};
  bool follow_camera = true;  // keep each skeleton centred as it travels
  bool show_mesh = true;      // draw a glTF clip's skinned mesh in the viewports
  bool show_bones = true;     // draw the bones (always, for a clip without a mesh)
  // The inspector's selection.
  Side inspect_side = Side::kSource;
  int selected_joint = 0;
  std::string screenshot_request;  // a path: the app saves the next frame there
  struct UiState {                 // what panels keep between frames
    std::string source_field, target_field;  // typed paths
    std::vector<bool> loss_shown;            // per loss term
  } ui;

  const ClipView* view(Side side) const;  // the source, or the preview/target pose set

 private:
  bool apply_source(Result<SourceDocument> doc, const std::string& path);
  bool apply_target(Result<TargetDocument> doc, const std::string& path);
  void apply_finished_loads();
  void start_preview_job(std::shared_ptr<const engine::Clip> clip);
  void poll_preview_job();
  void recompute_pairing();
  void rebuild_strips();
  std::vector<std::unique_ptr<FileLoad>> loads_;
  // Snapshot previews become ClipViews off the GUI thread; one at a time, the newest waits.
  std::future<Result<ClipView>> preview_job_;
  std::shared_ptr<const engine::Clip> preview_waiting_;
  int preview_generation_ = 0, preview_job_generation_ = 0;  // a load or a new run drops older jobs
  int failed_loads_ = 0;
};

}  // namespace p2m::studio
