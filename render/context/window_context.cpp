#include "render/context/window_context.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <mutex>
#include <vector>

#include "io/core/error.h"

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

namespace {
WindowEvents& EventsOf(GLFWwindow* w) { return *static_cast<WindowEvents*>(glfwGetWindowUserPointer(w)); }

char KeyChar(int key) {
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return static_cast<char>('a' + (key - GLFW_KEY_A));
  if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9) return static_cast<char>('0' + (key - GLFW_KEY_0));
  switch (key) {
    case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: return '+';
    case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: return '-';
    case GLFW_KEY_ESCAPE: return '\x1b';
    default: return '\0';
  }
}
}  // namespace

void WindowContext::SetEvents(WindowEvents events) {
  events_ = std::move(events);
  glfwSetWindowUserPointer(window_, &events_);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
    const char c = KeyChar(key);
    if (c != '\0' && action != GLFW_RELEASE && EventsOf(w).on_key) EventsOf(w).on_key(c);
  });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
    if (!EventsOf(w).on_button || button > GLFW_MOUSE_BUTTON_RIGHT) return;
    double x = 0, y = 0;
    glfwGetCursorPos(w, &x, &y);
    EventsOf(w).on_button(button == GLFW_MOUSE_BUTTON_LEFT ? 0 : 1, action == GLFW_PRESS,
                          (mods & GLFW_MOD_SHIFT) != 0, x, y);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
    if (EventsOf(w).on_cursor) EventsOf(w).on_cursor(x, y);
  });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) {
    if (EventsOf(w).on_scroll) EventsOf(w).on_scroll(dy);
  });
}

void WindowContext::SetTitle(const std::string& title) const { glfwSetWindowTitle(window_, title.c_str()); }
void WindowContext::SetSize(int width, int height) const { glfwSetWindowSize(window_, width, height); }
void WindowContext::RequestClose() const { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

Image WindowContext::ReadPixels() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<uint8_t> bytes(static_cast<size_t>(w) * h * 3);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, bytes.data());
  Image pixels(w, h, 3);
  for (int y = 0; y < h; ++y) {  // a window's row 0 is its bottom
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        pixels.at(x, y, c) = bytes[(static_cast<size_t>(h - 1 - y) * w + x) * 3 + c] / 255.0f;
      }
    }
  }
  return pixels;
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
