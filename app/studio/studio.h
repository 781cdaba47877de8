// The studio's model: open documents, pairing, playback, the training session, the preview and
// the log. No UI and no GL here; panels read it and call its actions, tests drive it directly.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "app/studio/contact_strips.h"
#include "app/studio/document.h"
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
  bool open_source(const std::string& path);
  bool open_target(const std::string& path);
  // A file dropped on the window at horizontal fraction x_frac: the left half opens a source.
  bool open_dropped(const std::string& path, float x_frac);
  void set_pairing_edits(const PairingEdits& edits);
  bool start_training();
  bool export_retargeted(const std::string& path);
  bool save_model(const std::string& path);
  bool load_model(const std::string& path);

  // Once per UI frame: playback clock, training snapshots, preview and strips.
  void update(double dt_s);
  void shutdown();  // stops and joins the training worker

  int threads_for_training() const;  // the setting, or cores - 1 (at least 1)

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
  void repair();
  void rebuild_strips();
};

}  // namespace p2m::studio
