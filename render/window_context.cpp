#include "render/window_context.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <mutex>

#include "io/error.h"

namespace ulr {
namespace {

std::string& LastGlfwError() {
  static std::string error;
  return error;
}

// glfwInit once per process; glfwTerminate would invalidate every other window.
void InitializeGlfw() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    glfwSetErrorCallback([](int, const char* description) { LastGlfwError() = description; });
    ok = glfwInit() == GLFW_TRUE;
  });
  if (!ok) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    throw Error(StrCat("cannot open a window: ", LastGlfwError(),
                       (display || wayland) ? "" : " (DISPLAY is not set)",
                       "; for headless rendering use `ulr render`"));
  }
}

}  // namespace

WindowContext::WindowContext(const WindowOptions& options) {
  InitializeGlfw();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
  window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    throw Error(StrCat("cannot create a window with an OpenGL 4.5 core context: ",
                       LastGlfwError()));
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(options.vsync ? 1 : 0);
}

WindowContext::~WindowContext() {
  if (window_ != nullptr) glfwDestroyWindow(window_);
}

bool WindowContext::ShouldClose() const { return glfwWindowShouldClose(window_) == GLFW_TRUE; }
void WindowContext::SwapBuffers() const { glfwSwapBuffers(window_); }
void WindowContext::PollEvents() const { glfwPollEvents(); }
void WindowContext::FramebufferSize(int& width, int& height) const {
  glfwGetFramebufferSize(window_, &width, &height);
}

}  // namespace ulr
