// What both run modes do first: open the files of the command line, or reopen last session's.
#include "app/studio/run.h"

namespace p2m::studio {

bool open_startup_files(Studio& studio, const StudioOptions& options, bool in_background) {
  if (in_background) {
    // The window is up at once; the files arrive when read, then training starts (if asked).
    if (!options.files.empty()) {
      studio.request_open(Side::kSource, options.files[0]);
      if (options.files.size() > 1) studio.request_open(Side::kTarget, options.files[1]);
    } else {
      if (!studio.settings.source_path.empty()) studio.request_open(Side::kSource, studio.settings.source_path);
      if (!studio.settings.target_path.empty()) studio.request_open(Side::kTarget, studio.settings.target_path);
    }
    if (options.train_steps > 0) {
      studio.settings.train_steps = options.train_steps;
      studio.train_when_loaded = true;
    }
    return true;
  }
  bool ok = true;
  if (!options.files.empty()) {
    ok = studio.open_source(options.files[0]) && ok;
    if (options.files.size() > 1) ok = studio.open_target(options.files[1]) && ok;
  } else {
    // The previous session's files; a file gone since is a log line, not a failure.
    if (!studio.settings.source_path.empty()) studio.open_source(studio.settings.source_path);
    if (!studio.settings.target_path.empty()) studio.open_target(studio.settings.target_path);
  }
  if (options.train_steps > 0) {
    studio.settings.train_steps = options.train_steps;
    ok = studio.start_training() && ok;
  }
  return ok;
}

}  // namespace p2m::studio
