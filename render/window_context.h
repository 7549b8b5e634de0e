// A window with an OpenGL 4.5 core context, through GLFW (X11 or Wayland), for `ulr view`.
// Headless work uses HeadlessContext instead; the two never share a file.
#pragma once

#include <string>

struct GLFWwindow;

namespace ulr {

struct WindowOptions {
  int width = 1024;          // framebuffer size requested, pixels
  int height = 768;
  std::string title = "ulr";
  bool visible = true;       // false: a hidden window (still needs a display)
  bool vsync = true;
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
  bool ShouldClose() const;
  void SwapBuffers() const;
  void PollEvents() const;
  void FramebufferSize(int& width, int& height) const;

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace ulr
