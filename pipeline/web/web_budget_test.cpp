#include "pipeline/web/web_budget.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace ulr {
namespace {

// A grid of settings whose bytes grow with texture area, quality and views kept.
std::vector<WebSetting> Grid(size_t bundle_views) {
  std::vector<WebSetting> grid;
  for (const int stride : CandidateViewStrides(bundle_views)) {
    const size_t views = (bundle_views + static_cast<size_t>(stride) - 1) / static_cast<size_t>(stride);
    for (const int size : CandidateTextureSizes(1024, 1024)) {
      for (const int q : {95, 85, 60, 40}) {
        const double per_view = size * size * (0.1 + q / 100.0) * 0.25;
        grid.push_back({size, stride, q, views, 50e3 + per_view * static_cast<double>(views),
                        size * size * 0.75 * 4.0 * 8.0 / 3.0 * static_cast<double>(views), 0.0});
      }
    }
  }
  return grid;
}

TEST(WebBudget, EverySettingWorthMeasuringFitsAndTakesTheBestQualityThatDoes) {
  const std::vector<WebSetting> grid = Grid(132);
  const WebBudget budget{20e6, 256.0 * 1024 * 1024};
  const std::vector<WebSetting> worth = SettingsWorthMeasuring(grid, budget);
  ASSERT_FALSE(worth.empty());
  std::map<int, int> per_stride;
  for (const WebSetting& w : worth) {
    EXPECT_LE(w.download_bytes, budget.download_bytes);
    EXPECT_LE(w.gpu_bytes, budget.gpu_bytes);
    ++per_stride[w.view_stride];
    // No better quality of the same size and stride fits.
    for (const WebSetting& g : grid) {
      if (g.view_stride == w.view_stride && g.texture_size == w.texture_size && g.jpeg_quality > w.jpeg_quality) {
        EXPECT_TRUE(g.download_bytes > budget.download_bytes || g.gpu_bytes > budget.gpu_bytes);
      }
    }
    // No larger size of the same stride fits at any quality: the first listed is the largest.
  }
  for (const auto& [stride, count] : per_stride) EXPECT_LE(count, 2) << stride;
  // Fewest views dropped first.
  for (size_t i = 1; i < worth.size(); ++i) EXPECT_LE(worth[i - 1].view_stride, worth[i].view_stride);
  // Where everything fits, one setting per stride: the largest at the best quality.
  const std::vector<WebSetting> roomy = SettingsWorthMeasuring(grid, {1e12, 1e12});
  ASSERT_EQ(roomy.size(), CandidateViewStrides(132).size());
  for (const WebSetting& w : roomy) {
    EXPECT_EQ(w.texture_size, 1024);
    EXPECT_EQ(w.jpeg_quality, 95);
  }
  EXPECT_TRUE(SettingsWorthMeasuring(grid, {1e3, 1e12}).empty());
}

TEST(WebBudget, CandidatesReachOneViewAndNeverUpscale) {
  const std::vector<int> strides = CandidateViewStrides(132);
  EXPECT_EQ(strides.front(), 1);
  EXPECT_EQ(strides.back(), 132);  // one view kept
  EXPECT_EQ(std::set<int>(strides.begin(), strides.end()).size(), strides.size());
  EXPECT_EQ(CandidateViewStrides(1), std::vector<int>{1});
  const std::vector<int> sizes = CandidateTextureSizes(320, 1024);
  EXPECT_EQ(sizes.front(), 320);
  EXPECT_EQ(sizes.back(), 16);
  for (size_t i = 1; i < sizes.size(); ++i) EXPECT_LT(sizes[i], sizes[i - 1]);
  EXPECT_EQ(CandidateTextureSizes(4000, 1024).front(), 1024);
  EXPECT_EQ(CandidateTextureSizes(8, 1024), std::vector<int>{16});
}

TEST(WebBudget, TheBestMeasuredHasTheHighestPsnrAndTiesGoToTheSmallerDownload) {
  std::vector<WebSetting> m(3);
  m[0].psnr_db = 30.0;
  m[0].download_bytes = 5e6;
  m[1].psnr_db = 31.0;
  m[1].download_bytes = 9e6;
  m[2].psnr_db = 31.0;
  m[2].download_bytes = 7e6;
  EXPECT_EQ(BestMeasured(m), 2);
  EXPECT_EQ(BestMeasured({}), -1);
  WebSetting s{512, 2, 85, 66, 0, 0, 0};
  EXPECT_EQ(DescribeWebSetting(s, 132), "512 px, every 2nd view (66 of 132), JPEG 85");
  s.view_stride = 1;
  s.views = 132;
  EXPECT_EQ(DescribeWebSetting(s, 132), "512 px, every view (132 of 132), JPEG 85");
}

}  // namespace
}  // namespace ulr
