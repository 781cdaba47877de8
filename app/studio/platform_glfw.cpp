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
