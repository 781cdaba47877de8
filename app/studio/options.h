// p2m-studio's command line: files to open, --headless screenshots, scripted runs.
#pragma once

#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::studio {

struct StudioOptions {
  std::vector<std::string> files;  // the first is the source clip, the second the target pose set
  bool headless = false;
  std::string screenshot;          // --headless: the PNG to write
  int frames = 3;                  // --headless: UI frames to draw (at least)
  int train_steps = 0;             // > 0: train this many steps on the worker while drawing
  double exit_after_s = 0;         // > 0: a windowed run quits by itself
  std::string config;              // settings file (default: default_settings_path())
  int width = 1280, height = 800;  // --headless framebuffer; the window's first size
  int threads = 0;                 // compute threads for training (0: cores - 1)
  std::string variant;             // empty: the saved setting
  int batch_size = 0, window = 0;  // > 0: override the trainer's batch size / window (quick scripted runs)
  bool help = false;               // --help: print studio_help() and nothing else
};

// `p2m-studio --help`: usage, what the modes do, every option.
std::string studio_help();
// argv without the program name. A failure is one line naming the option or the misuse.
Result<StudioOptions> parse_studio_options(const std::vector<std::string>& words);

}  // namespace p2m::studio
