// Parsing with the CLI's parser (app/args.h), so options behave like every `p2m` command's.
#include "app/studio/options.h"

#include <cstdio>

#include "app/args.h"
#include "retarget/config.h"

namespace p2m::studio {

std::string studio_usage() {
  return "usage: p2m-studio [FILES...] [--config PATH] [--train-steps N] [--threads K] [--variant V] [--exit-after S]\n"
         "                  [--batch N] [--window T]\n"
         "       p2m-studio --headless --screenshot PNG [--frames N] [--size WxH] [FILES...] [--train-steps N]\n\n"
         "FILES: the first is the source clip (.bvh, .gltf, .glb), the second the target pose set.\n"
         "--headless draws the whole UI into an offscreen (OSMesa) framebuffer and writes PNG; with\n"
         "--train-steps it trains on the worker thread while drawing and prints `ui_frame_ms mean=.. p95=..`.\n"
         "--exit-after S quits a windowed run after S seconds (after the training steps, if any).\n"
         "--config PATH: the settings file (default $XDG_CONFIG_HOME/p2m-studio/studio.ini).\n";
}

Result<StudioOptions> parse_studio_options(const std::vector<std::string>& words) {
  const std::vector<app::OptionSpec> spec = {
      {"--headless", false, false, false, "draw offscreen"},
      {"--screenshot", true, false, false, "PNG to write"},
      {"--frames", true, false, false, "UI frames to draw headless"},
      {"--train-steps", true, false, false, "train N steps"},
      {"--exit-after", true, false, false, "quit after S seconds"},
      {"--config", true, false, false, "settings file"},
      {"--size", true, false, false, "WxH"},
      {"--threads", true, false, false, "compute threads"},
      {"--variant", true, false, false, retarget::variant_choices(" | ", " | ")},
      {"--batch", true, false, false, "training batch size"},
      {"--window", true, false, false, "training window (frames)"},
      {"--help", false, false, false, "usage"},
  };
  auto a = app::parse_args(words, spec, "p2m-studio");
  if (!a) return a.status();
  StudioOptions o;
  o.help = a->has("--help");
  o.files = a->positional;
  o.headless = a->has("--headless");
  o.screenshot = a->get("--screenshot");
  o.config = a->get("--config");
  o.variant = a->get("--variant");
  if (Status s = app::parse_int_option(*a, "--frames", 1, 100000, &o.frames); !s) return s;
  if (Status s = app::parse_int_option(*a, "--train-steps", 0, 10000000, &o.train_steps); !s) return s;
  if (Status s = app::parse_int_option(*a, "--threads", 0, 64, &o.threads); !s) return s;
  if (Status s = app::parse_int_option(*a, "--batch", 0, 4096, &o.batch_size); !s) return s;
  if (Status s = app::parse_int_option(*a, "--window", 0, 100000, &o.window); !s) return s;
  if (Status s = app::parse_double_option(*a, "--exit-after", 0, 1e6, &o.exit_after_s); !s) return s;
  if (a->has("--size")) {
    const std::string v = a->get("--size");
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 320 || h < 240 || w > 8192 || h > 8192)
      return Status::error(format_error("--size", 0, "bad value", "WxH with 320..8192 x 240..8192 pixels", "'" + v + "'"));
    o.width = w;
    o.height = h;
  }
  if (retarget::Variant v; !o.variant.empty() && !retarget::variant_from_name(o.variant, &v))
    return Status::error(format_error("--variant", 0, "unknown variant", retarget::variant_choices(), "'" + o.variant + "'"));
  if (o.headless && o.screenshot.empty())
    return Status::error(format_error("p2m-studio", 0, "--headless needs --screenshot", "--screenshot FILE.png"));
  if (!o.headless && a->has("--screenshot"))
    return Status::error(format_error("p2m-studio", 0, "--screenshot without --headless", "--headless (or File > Screenshot in the window)"));
  if (o.files.size() > 2)
    return Status::error(format_error("p2m-studio", 0, "too many files", "at most a source and a target", std::to_string(o.files.size()) + " files"));
  return o;
}

}  // namespace p2m::studio
