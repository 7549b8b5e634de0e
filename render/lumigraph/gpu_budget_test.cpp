#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/core/error.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {
namespace {

std::vector<BundleView> Views(size_t count, int width, int height) {
  std::vector<BundleView> views(count);
  for (BundleView& v : views) v.camera = {width, height, 1.0 * width, 1.0 * width, 0.5 * width, 0.5 * height};
  return views;
}

// The texture size shrinks to the budget, never below 16 px; a budget not even 16 px
// textures fit is an error naming the option, not a render below the floor.
TEST(GpuBudget, TexturesShrinkToTheBudgetButNotBelowTheFloor) {
  const std::vector<BundleView> views = Views(66, 320, 240);
  const double roomy = EstimateGpuMemory(views, 1024).total_bytes() * 2;
  EXPECT_EQ(FitTextureSize(views, 1024, roomy), 1024);
  const double half = EstimateGpuMemory(views, 320).total_bytes() / 2;
  const int fitted = FitTextureSize(views, 1024, half);
  EXPECT_LT(fitted, 320);
  EXPECT_GE(fitted, 16);
  EXPECT_LE(EstimateGpuMemory(views, fitted).total_bytes(), half);
  // Just over what 16 px needs: 16 px, not 15 (0.9 x 17).
  const double floor = EstimateGpuMemory(views, 16).total_bytes();
  EXPECT_EQ(FitTextureSize(views, 17, floor), 16);
  try {
    FitTextureSize(views, 1024, 0.5 * floor);
    ADD_FAILURE() << "a budget below the floor was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--gpu-memory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("66 views even at 16 px"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ulr
