// A window with an OpenGL 4.5 core context, through GLFW (X11 or Wayland), for `ulr view`.
// Headless work uses HeadlessContext instead; the two never share a file.
#pragma once

#include <functional>
#include <string>

#include "io/image/image.h"

struct GLFWwindow;

namespace ulr {

struct WindowOptions {
  int width = 1024;          // framebuffer size requested, pixels
  int height = 768;
  std::string title = "ulr";
  bool visible = true;       // false: a hidden window (still needs a display)
  bool vsync = true;
};

// What the window reports. Keys arrive as lower-case characters ('m', '+', '-', '0'),
// '\x1b' for Escape; buttons as 0 left, 1 right.
struct WindowEvents {
  std::function<void(char key)> on_key;
  std::function<void(int button, bool pressed, bool shift, double x, double y)> on_button;
  std::function<void(double x, double y)> on_cursor;
  std::function<void(double dy)> on_scroll;
};

class WindowContext {
 public:
  // Opens the window and makes its context current. Throws ulr::Error when there is no
  // display or no GL 4.5 core context.
  explicit WindowContext(const WindowOptions& options);
  ~WindowContext();
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;

  GLFWwindow* handle() const { return window_; }
  void SetEvents(WindowEvents events);
  void SetTitle(const std::string& title) const;
  void SetSize(int width, int height) const;
  void RequestClose() const;
  // The back buffer's pixels, top row first, sRGB-encoded RGB in [0, 1].
  Image ReadPixels() const;
  bool ShouldClose() const;
  void SwapBuffers() const;
  void PollEvents() const;
  void FramebufferSize(int& width, int& height) const;

 private:
  GLFWwindow* window_ = nullptr;
  WindowEvents events_;
};

}  // namespace ulr
