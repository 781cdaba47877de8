// GLFW window, context and input. Drops are queued with the cursor position so the studio can
// tell a source (left half) from a target (right half).
#include "app/studio/platform_glfw.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>

namespace p2m::studio {

struct Window::Impl {
  GLFWwindow* window = nullptr;
  bool imgui = false;
  bool input = true;  // the first frame is always drawn
  std::vector<DroppedFile> dropped;
  ~Impl() {
    if (imgui) ImGui_ImplGlfw_Shutdown();
    if (window) glfwDestroyWindow(window);
    glfwTerminate();
  }
};

namespace {

std::string glfw_error() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text ? text : "unknown GLFW error";
}

void on_drop(GLFWwindow* w, int count, const char** paths) {
  auto* impl = static_cast<Window::Impl*>(glfwGetWindowUserPointer(w));
  double x = 0, y = 0;
  int width = 1, height = 1;
  glfwGetCursorPos(w, &x, &y);
  glfwGetWindowSize(w, &width, &height);
  for (int i = 0; i < count; ++i) impl->dropped.push_back({paths[i], static_cast<float>(x / std::max(1, width))});
}

// Installed before ImGui's backend, which chains to them: they only note that something happened.
Window::Impl* impl_of(GLFWwindow* w) { return static_cast<Window::Impl*>(glfwGetWindowUserPointer(w)); }
void note_input(GLFWwindow* w) { impl_of(w)->input = true; }
void on_cursor(GLFWwindow* w, double, double) { note_input(w); }
void on_button(GLFWwindow* w, int, int, int) { note_input(w); }
void on_scroll(GLFWwindow* w, double, double) { note_input(w); }
void on_key(GLFWwindow* w, int, int, int, int) { note_input(w); }
void on_char(GLFWwindow* w, unsigned) { note_input(w); }
void on_enter(GLFWwindow* w, int) { note_input(w); }
void on_focus(GLFWwindow* w, int) { note_input(w); }
void on_size(GLFWwindow* w, int, int) { note_input(w); }
void on_refresh(GLFWwindow* w) { note_input(w); }

render::GlProc lookup(const char* name) { return reinterpret_cast<render::GlProc>(glfwGetProcAddress(name)); }

}  // namespace

Window::Window() : impl_(std::make_unique<Impl>()) {}
Window::Window(Window&&) noexcept = default;
Window& Window::operator=(Window&&) noexcept = default;
Window::~Window() = default;

Result<Window> Window::create(int width, int height, const std::string& title) {
  if (!glfwInit())
    return Status::error(format_error("window", 0, "cannot initialise GLFW", "a display (set DISPLAY, or use --headless)", glfw_error()));
  Window w;  // from here on, ~Impl terminates GLFW on failure
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  w.impl_->window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!w.impl_->window)
    return Status::error(format_error("window", 0, "cannot open a window", "an OpenGL 3.3 core context", glfw_error()));
  glfwSetWindowUserPointer(w.impl_->window, w.impl_.get());
  glfwSetDropCallback(w.impl_->window, &on_drop);
  glfwSetCursorPosCallback(w.impl_->window, &on_cursor);
  glfwSetMouseButtonCallback(w.impl_->window, &on_button);
  glfwSetScrollCallback(w.impl_->window, &on_scroll);
  glfwSetKeyCallback(w.impl_->window, &on_key);
  glfwSetCharCallback(w.impl_->window, &on_char);
  glfwSetCursorEnterCallback(w.impl_->window, &on_enter);
  glfwSetWindowFocusCallback(w.impl_->window, &on_focus);
  glfwSetFramebufferSizeCallback(w.impl_->window, &on_size);
  glfwSetWindowRefreshCallback(w.impl_->window, &on_refresh);
  glfwMakeContextCurrent(w.impl_->window);
  glfwSwapInterval(1);
  return w;
}

render::GlProcLoader Window::proc_loader() { return &lookup; }

void Window::init_imgui() {
  // install_callbacks: the backend chains to callbacks set before it (our drop callback is not one it touches).
  ImGui_ImplGlfw_InitForOpenGL(impl_->window, true);
  impl_->imgui = true;
}

void Window::shutdown_imgui() {
  if (impl_->imgui) ImGui_ImplGlfw_Shutdown();
  impl_->imgui = false;
}

void Window::poll() {
  glfwPollEvents();
  ImGui_ImplGlfw_NewFrame();
}

void Window::wait_events(double timeout_s) {
  if (timeout_s > 0) glfwWaitEventsTimeout(timeout_s);
  else glfwPollEvents();
}

bool Window::take_input() {
  const bool any = impl_->input || !impl_->dropped.empty();
  impl_->input = false;
  return any;
}

void Window::begin_imgui_frame() { ImGui_ImplGlfw_NewFrame(); }

void Window::swap() { glfwSwapBuffers(impl_->window); }
bool Window::should_close() const { return glfwWindowShouldClose(impl_->window); }
void Window::get_framebuffer_size(int* w, int* h) const { glfwGetFramebufferSize(impl_->window, w, h); }
void Window::get_window_size(int* w, int* h) const { glfwGetWindowSize(impl_->window, w, h); }

std::vector<DroppedFile> Window::take_dropped() {
  std::vector<DroppedFile> out;
  out.swap(impl_->dropped);
  return out;
}

}  // namespace p2m::studio
