// Runs under a display (CI: xvfb-run): the GLFW window context `ulr view` will use.
#include "render/context/window_context.h"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>

namespace ulr {
namespace {

TEST(WindowContext, OpensAGl45CoreWindowAndDraws) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "no display (run under xvfb-run)";
  WindowContext window({64, 48, "ulr test", /*visible=*/true, /*vsync=*/false});
  EXPECT_GE(epoxy_gl_version(), 45);
  int width = 0, height = 0;
  window.FramebufferSize(width, height);
  ASSERT_GT(width, 0);
  glViewport(0, 0, width, height);
  glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  std::array<unsigned char, 4> pixel{};
  glReadPixels(width / 2, height / 2, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixel.data());
  EXPECT_EQ(pixel[0], 0);
  EXPECT_EQ(pixel[1], 255);
  window.SwapBuffers();
  window.PollEvents();
  EXPECT_FALSE(window.ShouldClose());
}

}  // namespace
}  // namespace ulr
