// The two ways the studio runs: a window (GLFW) or --headless (OSMesa, one PNG). Both go
// init -> loop -> shutdown in reverse and return the process exit code.
#pragma once

#include "app/studio/options.h"
#include "app/studio/studio.h"

namespace p2m::studio {

// Opens the files given (or the ones saved in the settings) and starts training if asked;
// errors are in the log. Returns false when a file named on the command line failed.
// in_background: the files load on worker threads and training starts once they are in
// (Studio::failed_loads() tells about failures later); otherwise everything happens now.
bool open_startup_files(Studio& studio, const StudioOptions& options, bool in_background = false);

int run_headless(Studio& studio, const StudioOptions& options);
int run_windowed(Studio& studio, const StudioOptions& options);

}  // namespace p2m::studio
