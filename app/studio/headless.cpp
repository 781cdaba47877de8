// --headless: the whole UI into an OSMesa framebuffer through the same Frontend as the window.
// With --train-steps the worker trains while frames are drawn; the frame times measured while it
// runs are printed as `ui_frame_ms mean=... p95=...` (the work of each drawn frame; while training
// the loop is paced like the window's and draws only frames whose content changed).
#include <chrono>
#include <cstdio>
#include <thread>

#include <imgui.h>

#include "app/studio/frame_pacer.h"
#include "app/studio/frame_stats.h"
#include "app/studio/frontend.h"
#include "app/studio/run.h"
#include "engine/offscreen/offscreen_context.h"
#include "engine/render/gl_loader.h"
#include "engine/render/image.h"
#include "retarget/nn/parallel.h"

namespace p2m::studio {

namespace {

// A run that never ends (a hung worker) must not hang CI.
constexpr double kMaxHeadlessSeconds = 900;

int fail(const std::string& message) {
  std::fprintf(stderr, "p2m-studio: %s\n", message.c_str());
  return 1;
}

void print_log_errors(const Studio& studio) {
  for (const LogEntry& e : studio.log.entries())
    if (e.level == LogLevel::kError) std::fprintf(stderr, "p2m-studio: %s\n", e.text.c_str());
}

}  // namespace

int run_headless(Studio& studio, const StudioOptions& options) {
  using Clock = std::chrono::steady_clock;
  // init
  auto context = offscreen::OffscreenContext::create(options.width, options.height);
  if (!context) return fail(context.message());
  if (Status s = render::load_gl(offscreen::OffscreenContext::proc_loader()); !s) return fail(s.message());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; the studio's settings file keeps the sizes
  io.DisplaySize = ImVec2(static_cast<float>(options.width), static_cast<float>(options.height));
  int code = 0;
  {
    auto frontend = Frontend::create();
    if (!frontend) {
      ImGui::DestroyContext();
      return fail(frontend.message());
    }
    const bool files_ok = open_startup_files(studio, options);
    if (!files_ok) code = 1;
    const bool training = options.train_steps > 0 && studio.training.busy();
    if (options.train_steps > 0 && !training) code = 1;

    // loop: a fixed step for the clock (a deterministic picture), wall time for the statistics.
    // While training it runs like the window: turns at most 60 a second, sleeping in between,
    // and a frame is drawn only when the screen changed; ui_frame_ms is each drawn frame's work.
    FramePacer pacer;
    FrameStats stats;
    const auto start = Clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    int drawn = 0;
    double measured_s = 0, measure_from = -1;
    for (int frame = 0;; ++frame) {
      const bool want_more = frame < options.frames || studio.training.busy() || studio.preview_pending();
      if (!want_more) break;
      if (seconds() > kMaxHeadlessSeconds) {
        code = fail("gave up after " + std::to_string(static_cast<int>(kMaxHeadlessSeconds)) + " s (training still " +
                    session_state_name(studio.training.state()) + ")");
        break;
      }
      const bool paced = studio.training.busy() || studio.preview_pending();
      if (paced) std::this_thread::sleep_for(std::chrono::duration<double>(pacer.wait_s(seconds(), animating(studio))));
      const double turn = seconds();
      pacer.begin_turn(turn);
      io.DeltaTime = 1.0f / 60.0f;
      studio.update(io.DeltaTime);
      const bool measuring = studio.training.state() == SessionState::kRunning;
      if (measuring && measure_from < 0) measure_from = turn;
      if (!measuring && measure_from >= 0) measured_s += turn - measure_from, measure_from = -1;
      if (paced && !pacer.should_draw(screen_state(studio), false, turn)) continue;
      const auto frame_start = Clock::now();
      {
        const nn::ComputeHold hold;  // the training waits while the frame has the cores
        if (Status s = frontend->draw(studio, options.width, options.height); !s) {
          code = fail(s.message());
          break;
        }
        finish_gl();  // the frame is only done when llvmpipe has drawn it
      }
      if (paced) pacer.drew(std::chrono::duration<double>(frame_start - start).count(), seconds(), studio.training.busy());
      if (measuring) {
        stats.add(std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count());
        ++drawn;
      }
    }
    if (measure_from >= 0) measured_s += seconds() - measure_from;
    // One more frame so the picture shows the final state of the run.
    io.DeltaTime = 1.0f / 60.0f;
    if (Status s = frontend->frame(studio, options.width, options.height); !s && code == 0) code = fail(s.message());
    render::Image image{options.width, options.height, context->read_rgba()};
    if (Status s = render::write_png(options.screenshot, image); !s) code = fail(s.message());
    else std::printf("%s\n", options.screenshot.c_str());
    if (options.train_steps > 0) {
      std::printf("training: %s at step %d/%d, %.2f steps/s (%s)\n", session_state_name(studio.training.state()),
                  studio.training.step(), studio.training.total_steps(), studio.training.steps_per_s(),
                  studio.training.message().c_str());
      std::printf("ui_frame_ms mean=%.2f p95=%.2f frames=%d drawn_fps=%.1f threads=%d\n", stats.mean_ms(),
                  stats.percentile_ms(0.95), stats.count(), measured_s > 0 ? drawn / measured_s : 0.0,
                  studio.threads_for_training());
      if (studio.training.state() != SessionState::kFinished) code = 1;
    }
    print_log_errors(studio);
    // shutdown, in reverse
    studio.shutdown();
  }
  ImGui::DestroyContext();
  return code;
}

}  // namespace p2m::studio
