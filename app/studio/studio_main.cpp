// p2m-studio: parse the command line, load the settings, run windowed or headless, save the
// settings. The GUI's whole life is init -> loop -> shutdown inside run_*.
#include <cstdio>

#include "app/studio/options.h"
#include "app/studio/run.h"
#include "app/studio/settings.h"
#include "app/studio/studio.h"

using namespace p2m::studio;

int main(int argc, char** argv) {
  auto options = parse_studio_options(std::vector<std::string>(argv + 1, argv + argc));
  if (!options) {
    std::fprintf(stderr, "p2m-studio: %s\n", options.message().c_str());
    return 2;
  }
  if (options->help) {
    std::printf("%s", studio_help().c_str());
    return 0;
  }
  const std::string config = options->config.empty() ? default_settings_path() : options->config;
  LoadedSettings loaded = load_settings(config);
  // A bad settings file is one warning, on stderr and in the log; the studio starts anyway.
  for (const std::string& w : loaded.warnings) std::fprintf(stderr, "p2m-studio: warning: %s\n", w.c_str());
  Studio studio(loaded.settings);
  for (const std::string& w : loaded.warnings) studio.log.warning(w);
  if (options->threads > 0) studio.settings.compute_threads = options->threads;
  if (!options->variant.empty()) studio.settings.variant = options->variant;
  if (options->batch_size > 0) studio.settings.batch_size = options->batch_size;
  if (options->window > 0) studio.settings.window = options->window;

  const int code = options->headless ? run_headless(studio, *options) : run_windowed(studio, *options);
  // A headless run leaves the user's settings alone unless they named a file for it.
  if (!options->headless || !options->config.empty()) {
    if (p2m::Status s = save_settings(config, studio.settings); !s) std::fprintf(stderr, "p2m-studio: %s\n", s.message().c_str());
  }
  return code;
}
