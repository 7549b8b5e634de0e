#include "render/lumigraph/blend_weights.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ulr {
namespace {

// The single-precision formula (what lumigraph.frag evaluates, mirrored on the CPU)
// against the long-double reference over h = 1 - c in [1e-7, 1) and alpha in [1, 1e4].
// Documented bound: |log w_float - log w_ref| <= 2e-6 * (1 + |log w_ref|). Since the
// blend normalizes weights, an error in log w is a relative error of the weight.
TEST(BlendWeights, FloatFormulaMatchesLongDoubleReference) {
  double worst = 0.0;
  for (int i = 0; i < 700; ++i) {
    const float h = static_cast<float>(std::pow(10.0, -7.0 + 0.01 * i));  // up to 0.977
    for (double log_alpha = 0.0; log_alpha <= 4.0; log_alpha += 0.05) {
      const float alpha = static_cast<float>(std::pow(10.0, log_alpha));
      const long double reference = LogImprovedWeightReference(h, alpha);
      const float approx = LogImprovedWeightFloat(h, alpha);
      ASSERT_TRUE(std::isfinite(approx)) << "h " << h << " alpha " << alpha;
      const double error = std::abs(static_cast<double>(approx - reference)) /
                           (1.0 + std::abs(static_cast<double>(reference)));
      worst = std::max(worst, error);
      ASSERT_LE(error, 2e-6) << "h " << h << " alpha " << alpha << " ref " << static_cast<double>(reference)
                             << " float " << approx;
    }
  }
  std::cout << "worst relative error of log w in float: " << worst << "\n";
}

TEST(BlendWeights, MatchesTheSeedPaperFormula) {
  // w = 1 / (1 - c^alpha) - 1 where it is well conditioned.
  for (double c : {0.1, 0.5, 0.9, 0.99}) {
    for (double alpha : {1.0, 16.0, 100.0}) {
      // Only where the paper's form does not cancel (c^alpha not tiny): elsewhere it
      // is the formula that is wrong, which is why the shader does not use it.
      if (std::pow(c, alpha) < 1e-6) continue;
      const double w = 1.0 / (1.0 - std::pow(c, alpha)) - 1.0;
      EXPECT_NEAR(static_cast<double>(LogImprovedWeightReference(1.0 - c, alpha)), std::log(w), 1e-9);
    }
  }
}

TEST(BlendWeights, EdgesAreDefined) {
  EXPECT_EQ(LogImprovedWeightFloat(1.0f, 16.0f), -INFINITY);  // c = 0: no weight
  EXPECT_EQ(LogImprovedWeightFloat(1.5f, 16.0f), -INFINITY);  // c < 0: back-projection
  EXPECT_EQ(LogImprovedWeightFloat(0.0f, 16.0f), INFINITY);   // the epipole: the view alone
  // At alpha = 1e4 a view 30 degrees off has w ~ 1e-6000: it underflows any float,
  // but its log does not, so it still counts where it is the only view.
  const float far = LogImprovedWeightFloat(static_cast<float>(1.0 - std::cos(std::numbers::pi / 6)), 1e4f);
  EXPECT_TRUE(std::isfinite(far));
  EXPECT_LT(far, -1000.0f);
  // Monotone: closer views weigh more.
  float previous = INFINITY;
  for (float h = 1e-6f; h < 1.0f; h *= 1.5f) {
    const float w = LogImprovedWeightFloat(h, 16.0f);
    EXPECT_LT(w, previous);
    previous = w;
  }
}

TEST(BlendWeights, HalfAngleHasNoCancellation) {
  const Eigen::Vector3d u(1, 0, 0);
  const double angle = 1e-6;
  const Eigen::Vector3d v(std::cos(angle), std::sin(angle), 0);
  // 1 - cos(1e-6) = 5e-13; 1 - u.v in double loses most digits of it.
  EXPECT_NEAR(OneMinusCosine(u, v) / (0.5 * angle * angle), 1.0, 1e-6);
}

TEST(BlendWeights, AutoAlphaFollowsTheCaptureDensity) {
  const auto ring = [](int count) {
    std::vector<Eigen::Vector3d> centers;
    for (int i = 0; i < count; ++i) {
      const double a = 2.0 * std::numbers::pi * i / count;
      centers.emplace_back(3.0 * std::cos(a), 3.0 * std::sin(a), 0.0);
    }
    return centers;
  };
  const double sparse = AutoAlpha(ring(12), Eigen::Vector3d::Zero());
  const double dense = AutoAlpha(ring(36), Eigen::Vector3d::Zero());
  EXPECT_NEAR(MedianNeighbourAngle(ring(12), Eigen::Vector3d::Zero()), std::numbers::pi / 6, 1e-9);
  EXPECT_GT(dense, 8.0 * sparse);  // alpha ~ 1/theta^2: 9x for 3x denser
  // c^alpha = 1/2 at the neighbour spacing.
  EXPECT_NEAR(std::pow(std::cos(std::numbers::pi / 6), sparse), 0.5, 1e-9);
  EXPECT_EQ(AutoAlpha({Eigen::Vector3d(1, 0, 0)}, Eigen::Vector3d::Zero()), 16.0);
  EXPECT_LE(AutoAlpha(ring(100000 / 10), Eigen::Vector3d::Zero()), 10000.0);
  // Three or two views round the object (neighbours 120 and 180 degrees apart: c < 0,
  // no alpha halves the weight there): the flattest weight, never NaN.
  EXPECT_EQ(AutoAlpha(ring(3), Eigen::Vector3d::Zero()), 1.0);
  EXPECT_EQ(AutoAlpha(ring(2), Eigen::Vector3d::Zero()), 1.0);
}

}  // namespace
}  // namespace ulr

#include <epoxy/gl.h>

#include "render/context/headless_context.h"
#include "render/gl/gl_objects.h"
#include "render/gl/offscreen_target.h"
#include "render/gl/shader_library.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {
namespace {

// The shader's own formula, run on the GL driver, against the long-double reference.
TEST(BlendWeights, ShaderFormulaMatchesLongDoubleReferenceOnTheGpu) {
  HeadlessContext context;
  const int width = 256, height = 64;
  OffscreenTarget target(width, height);
  const std::string fragment = WithWeights(ShaderSource("test_weights.frag"));
  gl::Program program = gl::LinkProgram(
      {{GL_VERTEX_SHADER, "fullscreen.vert", ShaderSource("fullscreen.vert")},
       {GL_FRAGMENT_SHADER, "test_weights.frag", fragment}});
  gl::VertexArray empty = gl::CreateVertexArray();
  target.Bind();
  glDisable(GL_DEPTH_TEST);
  glUseProgram(program.id());
  glUniform2f(glGetUniformLocation(program.id(), "u_size"), width, height);
  glBindVertexArray(empty.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  const Image values = target.ReadRgba();
  double worst = 0.0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float log_w = values.at(x, y, 0), h = values.at(x, y, 1), alpha = values.at(x, y, 2);
      ASSERT_TRUE(std::isfinite(log_w)) << "h " << h << " alpha " << alpha;
      const long double reference = LogImprovedWeightReference(h, alpha);
      const double error = std::abs(static_cast<double>(log_w - reference)) /
                           (1.0 + std::abs(static_cast<double>(reference)));
      worst = std::max(worst, error);
      ASSERT_LE(error, 2e-5) << "h " << h << " alpha " << alpha;
    }
  }
  std::cout << "worst relative error of log w in the shader (" << context.Description()
            << "): " << worst << "\n";
}

}  // namespace
}  // namespace ulr
