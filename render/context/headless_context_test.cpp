#include "render/context/headless_context.h"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "io/core/error.h"
#include "render/context/window_context.h"
#include "render/gl/offscreen_target.h"
#include "render/gl/projection.h"

namespace ulr {
namespace {

TEST(HeadlessContext, StartsWithNoDisplay) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  HeadlessContext context;
  EXPECT_GE(epoxy_gl_version(), 45) << context.Description();
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  EXPECT_NE(context.Description().find("EGL"), std::string::npos);
}

TEST(HeadlessContext, RendersIntoAnOffscreenTargetAndReadsBack) {
  ::unsetenv("DISPLAY");
  HeadlessContext context;
  OffscreenTarget target(7, 5);
  target.Bind();
  glClearColor(0.25f, 2.5f, -1.0f, 0.75f);  // float target: values outside [0, 1] survive
  glClear(GL_COLOR_BUFFER_BIT);
  // Paint the top image row (framebuffer row 0 is image row 0, render/projection.h).
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, 7, 1);
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const Image image = target.ReadRgba();
  ASSERT_EQ(image.width, 7);
  ASSERT_EQ(image.height, 5);
  EXPECT_EQ(image.at(3, 0, 0), 1.0f);
  EXPECT_EQ(image.at(3, 4, 0), 0.25f);
  EXPECT_EQ(image.at(3, 4, 1), 2.5f);
  EXPECT_EQ(image.at(3, 4, 2), -1.0f);
}

TEST(HeadlessContext, UnknownPlatformIsAClearError) {
  try {
    HeadlessContext context({"x11", -1});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown EGL platform"), std::string::npos);
  }
}

TEST(Projection, PixelCentresMapToFramebufferCentres) {
  const PinholeCamera camera{64, 48, 50.0, 52.0, 31.3, 24.9};
  const Eigen::Matrix4d clip_from_cam = ClipFromCamera(camera, 0.1, 10.0);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.1, -0.2, 2.0), Eigen::Vector3d(-0.5, 0.3, 5.0)}) {
    const Eigen::Vector4d clip = clip_from_cam * x.homogeneous();
    const Eigen::Vector2d ndc = clip.head<2>() / clip.w();
    const Eigen::Vector2d pixel = camera.Project(x);
    // Window coordinates: (ndc + 1) / 2 * size; framebuffer pixel i spans [i, i + 1].
    EXPECT_NEAR((ndc.x() + 1.0) * 0.5 * camera.width, pixel.x(), 1e-12);
    EXPECT_NEAR((ndc.y() + 1.0) * 0.5 * camera.height, pixel.y(), 1e-12);
  }
  // Depth: near -> -1, far -> +1.
  const Eigen::Vector4d n = clip_from_cam * Eigen::Vector4d(0, 0, 0.1, 1);
  const Eigen::Vector4d f = clip_from_cam * Eigen::Vector4d(0, 0, 10.0, 1);
  EXPECT_NEAR(n.z() / n.w(), -1.0, 1e-12);
  EXPECT_NEAR(f.z() / f.w(), 1.0, 1e-12);
}

}  // namespace
}  // namespace ulr

namespace ulr {
namespace {

TEST(WindowContext, WithoutADisplayIsAClearError) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  try {
    WindowContext window({64, 48, "ulr", false, false});
    FAIL() << "a window opened with no display";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ulr render"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ulr
