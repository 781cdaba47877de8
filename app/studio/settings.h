// What the studio remembers between runs (open files, recent files, layout, playback, training
// settings), as a JSON file under $XDG_CONFIG_HOME/p2m-studio/ or a --config path.
#pragma once

#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::studio {

struct Settings {
  std::string source_path;               // the open source clip ("" when none)
  std::string target_path;               // the open target pose set
  std::vector<std::string> recent;       // most recent first, at most kMaxRecent
  // Layout of the fixed panels, in pixels (clamped to the window when applied).
  int window_width = 1280, window_height = 800;
  int left_width = 300, right_width = 290, bottom_height = 270;
  // Playback.
  bool loop = true;
  double speed = 1.0;
  // Training.
  std::string variant = "p2m";           // p2m | frame-level | no-gan
  int train_steps = 2000;
  int compute_threads = 0;               // 0: the studio's default (cores - 1, at least 1)
  int preview_every = 25;
  int batch_size = 0;                    // 0: the trainer's default
  int window = 0;                        // 0: the trainer's default
  std::string model_path = "model.p2m";
  std::string export_path = "retargeted.bvh";
  std::string screenshot_path = "studio.png";
  // The pairing edits (PairingEdits): dropped joints and end-effector overrides "role=joint".
  std::vector<std::string> source_drop, target_drop, source_ee, target_ee;

  static constexpr int kMaxRecent = 10;
  void add_recent(const std::string& path);
};

// $XDG_CONFIG_HOME/p2m-studio/studio.json, else ~/.config/p2m-studio/studio.json.
std::string default_settings_path();

struct LoadedSettings {
  Settings settings;
  std::vector<std::string> warnings;  // at most one line, naming the file and what was skipped
};

// Settings never stop the studio. A missing file gives the defaults (first run). A file that is
// not a JSON object gives the defaults; a value of the wrong type or out of range keeps its
// default; an unknown key is skipped, so an older studio reads a newer file. Each of those is
// told in the one warning line.
LoadedSettings load_settings(const std::string& path);
// Creates the directory and writes the file atomically (engine/atomic_file.h).
Status save_settings(const std::string& path, const Settings& settings);

}  // namespace p2m::studio
