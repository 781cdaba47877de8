// The windowed studio: GLFW window -> GL -> ImGui -> frontend; the loop; shutdown in reverse.
// --exit-after quits by itself (after the --train-steps run has ended, if one was asked for).
// The loop sleeps in glfwWaitEventsTimeout and draws at most 60 frames a second, only on change.
#include <chrono>
#include <cstdio>

#include <imgui.h>

#include "app/studio/frame_pacer.h"
#include "app/studio/frame_stats.h"
#include "app/studio/frontend.h"
#include "app/studio/platform_glfw.h"
#include "app/studio/run.h"
#include "engine/render/gl_loader.h"
#include "retarget/nn/parallel.h"

namespace p2m::studio {

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "p2m-studio: %s\n", message.c_str());
  return 1;
}

// A scripted run waits this long past --exit-after for its training steps before giving up.
constexpr double kTrainingGraceSeconds = 600;

}  // namespace

int run_windowed(Studio& studio, const StudioOptions& options) {
  using Clock = std::chrono::steady_clock;
  const int width = options.width != 1280 || options.height != 800 ? options.width : studio.settings.window_width;
  const int height = options.width != 1280 || options.height != 800 ? options.height : studio.settings.window_height;
  auto window = Window::create(width, height, "Pose2Motion Studio");
  if (!window) return fail(window.message());
  if (Status s = render::load_gl(Window::proc_loader()); !s) return fail(s.message());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // fixed layout; sizes live in the studio's settings
  window->init_imgui();
  int code = 0;
  {
    auto frontend = Frontend::create(/*framebuffer_bgra=*/true);  // X11 TrueColor visuals
    if (!frontend) {
      window->shutdown_imgui();
      ImGui::DestroyContext();
      return fail(frontend.message());
    }
    // The files load on worker threads: the window is responsive from its first frame.
    open_startup_files(studio, options, /*in_background=*/true);
    FramePacer pacer;
    FrameStats stats;
    const auto start = Clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    double last_update = 0;
    int drawn = 0;
    double measured_s = 0, measure_from = -1;
    while (!window->should_close()) {
      window->wait_events(pacer.wait_s(seconds(), animating(studio)));
      const double now = seconds();
      pacer.begin_turn(now);
      const bool input = window->take_input();
      for (const DroppedFile& d : window->take_dropped()) studio.open_dropped(d.path, d.x_frac);
      studio.update(now - last_update);
      last_update = now;
      const bool measuring = studio.training.state() == SessionState::kRunning;
      if (measuring && measure_from < 0) measure_from = now;
      if (!measuring && measure_from >= 0) measured_s += now - measure_from, measure_from = -1;
      int fb_w = 0, fb_h = 0;
      window->get_framebuffer_size(&fb_w, &fb_h);
      if (fb_w > 0 && fb_h > 0 && pacer.should_draw(screen_state(studio), input, now)) {
        const auto frame_start = Clock::now();
        {
          const nn::ComputeHold hold;  // the training waits while the frame has the cores
          window->begin_imgui_frame();
          if (Status s = frontend->draw(studio, fb_w, fb_h); !s) {
            code = fail(s.message());
            break;
          }
          if (!studio.screenshot_request.empty()) {
            const std::string path = studio.screenshot_request;
            studio.screenshot_request.clear();
            if (Status s = render::write_png(path, read_framebuffer(fb_w, fb_h)); !s) studio.log.error(s.message());
            else studio.log.info("screenshot " + path);
          }
          window->swap();
        }
        pacer.drew(std::chrono::duration<double>(frame_start - start).count(), seconds(), studio.training.busy());
        if (measuring) {
          stats.add(std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count());
          ++drawn;
        }
      }
      if (frontend->quit_requested()) break;
      if (options.exit_after_s > 0) {
        const double t = seconds();
        const bool training_pending = options.train_steps > 0 && (studio.training.busy() || studio.train_when_loaded);
        if (t >= options.exit_after_s && (!training_pending || t >= options.exit_after_s + kTrainingGraceSeconds)) break;
      }
    }
    if (measure_from >= 0) measured_s += seconds() - measure_from;
    if (options.exit_after_s > 0 && studio.failed_loads() > 0) code = 1;  // scripted runs must see it
    window->get_window_size(&studio.settings.window_width, &studio.settings.window_height);
    if (options.train_steps > 0) {
      std::printf("training: %s at step %d/%d, %.2f steps/s\n", session_state_name(studio.training.state()),
                  studio.training.step(), studio.training.total_steps(), studio.training.steps_per_s());
      // Work of each drawn frame (events to swap) while training ran; frames are drawn only on change.
      std::printf("ui_frame_ms mean=%.2f p95=%.2f frames=%d drawn_fps=%.1f threads=%d\n", stats.mean_ms(),
                  stats.percentile_ms(0.95), stats.count(), measured_s > 0 ? drawn / measured_s : 0.0,
                  studio.threads_for_training());
      if (options.exit_after_s > 0 && studio.training.state() != SessionState::kFinished) code = 1;
    }
    studio.shutdown();  // the worker is stopped and joined before GL and ImGui go away
  }
  window->shutdown_imgui();
  ImGui::DestroyContext();
  return code;
}

}  // namespace p2m::studio
