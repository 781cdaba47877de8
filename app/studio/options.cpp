// The studio's command line on CLI11, set up as every `p2m` command's (app/cli_setup.h), so
// options, help and error lines behave the same.
#include "app/studio/options.h"

#include <CLI/CLI.hpp>

#include "app/cli_setup.h"
#include "app/cli_values.h"
#include "retarget/config.h"

namespace p2m::studio {
namespace {

constexpr app::PixelSize kMinSize{320, 240};
constexpr int kMaxSize = 8192;

const char* const kUsage =
    "p2m-studio [FILES...] [--config PATH] [--train-steps N] [--threads K] [--variant V] [--exit-after S]\n"
    "                  [--batch N] [--window T]\n"
    "       p2m-studio --headless --screenshot PNG [--frames N] [--size WxH] [FILES...] [--train-steps N]";

const char* const kDetails =
    "--headless draws the whole UI into an offscreen (OSMesa) framebuffer and writes PNG; with\n"
    "--train-steps it trains on the worker thread while drawing and prints `ui_frame_ms mean=.. p95=..`.\n"
    "--exit-after S quits a windowed run after S seconds (after the training steps, if any).";

// The studio's options on `cli`, bound to `o`; --size's text goes to `size` (read after parsing).
void declare(CLI::App& cli, StudioOptions* o, std::string* size) {
  app::set_help_layout(cli, kUsage, kDetails);
  std::vector<std::string> variants;
  for (const retarget::VariantName& v : retarget::kVariantNames) variants.push_back(v.name);
  cli.add_option("FILES", o->files, "the first is the source clip (.bvh, .gltf, .glb), the second the target pose set");
  cli.add_flag("--headless", o->headless, "draw offscreen (OSMesa) and write --screenshot");
  cli.add_option("--screenshot", o->screenshot, "--headless: the PNG to write")->type_name("PNG");
  cli.add_option("--frames", o->frames, "--headless: UI frames to draw (default 3)")->type_name("N")->check(app::integer_in(1, 100000));
  cli.add_option("--train-steps", o->train_steps, "train N steps on the worker while drawing")
      ->type_name("N")->check(app::integer_in(0, 10000000));
  cli.add_option("--exit-after", o->exit_after_s, "quit a windowed run after S seconds")->type_name("S")->check(app::number_in(0, 1e6));
  cli.add_option("--config", o->config, "the settings file (default $XDG_CONFIG_HOME/p2m-studio/studio.json)")
      ->type_name("PATH");
  cli.add_option("--size", *size, "the window's first size, or --headless's framebuffer (default 1280x800)")
      ->type_name("WxH")->check(app::pixel_size(kMinSize, kMaxSize));
  cli.add_option("--threads", o->threads, "compute threads for training (default: every core, like p2m train)")
      ->type_name("K")->check(app::integer_in(0, 64));
  cli.add_option("--variant", o->variant, retarget::variant_choices() + " (default: the saved setting)")
      ->type_name("V")->check(app::one_of(variants, "unknown variant"));
  cli.add_option("--batch", o->batch_size, "training batch size (default: the saved setting)")
      ->type_name("N")->check(app::integer_in(0, 4096));
  cli.add_option("--window", o->window, "training window in frames (default: the saved setting)")
      ->type_name("T")->check(app::integer_in(0, 100000));
  app::refuse_option_words_as_values(cli);
}

// A misuse of options that each parse: the same line shape as a parse failure.
Status misuse(const std::string& what, const std::string& expected, const std::string& found = {}) {
  std::string line = what + "; expected " + expected;
  if (!found.empty()) line += ", found " + found;
  return Status::error(line + " (see `p2m-studio --help`)");
}

constexpr const char* kDescription = "Pose2Motion Studio: pair, train, preview and export retargets";

}  // namespace

std::string studio_help() {
  StudioOptions o;
  std::string size;
  CLI::App cli(kDescription, "p2m-studio");
  declare(cli, &o, &size);
  return cli.help();
}

Result<StudioOptions> parse_studio_options(const std::vector<std::string>& words) {
  StudioOptions o;
  std::string size;
  CLI::App cli(kDescription, "p2m-studio");
  declare(cli, &o, &size);
  std::vector<std::string> reversed(words.rbegin(), words.rend());  // CLI11 takes a vector last word first
  try {
    cli.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    o.help = true;
    return o;
  } catch (const CLI::ParseError& e) {
    return Status::error(app::parse_error_line(cli, e));
  }
  if (!size.empty()) {
    const app::PixelSize s = *app::parse_pixel_size(size, kMinSize, kMaxSize);  // checked when parsed
    o.width = s.width;
    o.height = s.height;
  }
  if (o.headless && o.screenshot.empty()) return misuse("--headless needs --screenshot", "--screenshot FILE.png");
  if (!o.headless && !o.screenshot.empty())
    return misuse("--screenshot without --headless", "--headless (or File > Screenshot in the window)");
  if (o.files.size() > 2) return misuse("too many files", "at most a source and a target", std::to_string(o.files.size()) + " files");
  return o;
}

}  // namespace p2m::studio
