// The studio's platform layer: one GLFW window with a GL 3.3 core context, ImGui's GLFW input
// backend, and files dropped on the window. The only file besides its .cpp that sees GLFW.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/render/gl_loader.h"
#include "engine/status.h"

namespace p2m::studio {

struct DroppedFile {
  std::string path;
  float x_frac = 0;  // where on the window (0 = left edge, 1 = right edge)
};

class Window {
 public:
  // Initialises GLFW, opens the window and makes its context current.
  static Result<Window> create(int width, int height, const std::string& title);
  Window(Window&&) noexcept;
  Window& operator=(Window&&) noexcept;
  ~Window();  // destroys the window and terminates GLFW

  static render::GlProcLoader proc_loader();
  // After ImGui::CreateContext: ImGui's GLFW backend takes mouse, keyboard and resize input.
  void init_imgui();
  void shutdown_imgui();  // before ImGui::DestroyContext

  void poll();             // events, then ImGui's platform frame (display size, delta time, input)
  // Sleeps until an event arrives or timeout_s passes (0: only what is queued). Events are
  // queued for ImGui; begin_imgui_frame hands them over when a frame is drawn.
  void wait_events(double timeout_s);
  bool take_input();       // whether any input or window event came since the last call
  void begin_imgui_frame();
  void swap();
  bool should_close() const;
  void get_framebuffer_size(int* w, int* h) const;
  void get_window_size(int* w, int* h) const;
  std::vector<DroppedFile> take_dropped();

  struct Impl;  // public for GLFW's C callbacks

 private:
  Window();
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2m::studio
