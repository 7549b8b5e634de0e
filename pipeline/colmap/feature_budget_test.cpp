#include "pipeline/colmap/feature_budget.h"

#include <gtest/gtest.h>

#include "io/core/error.h"

namespace ulr {
namespace {

TEST(FeatureBudget, SmallPhotosKeepTheSmallPhotoThresholdAndLargeOnesColmapsDefault) {
  EXPECT_DOUBLE_EQ(FeatureBudgetFor(320, 0).peak_threshold, 0.002);
  EXPECT_DOUBLE_EQ(FeatureBudgetFor(640, 0).peak_threshold, 0.002);
  EXPECT_NEAR(FeatureBudgetFor(1600, 0).peak_threshold, 0.02 / 3, 1e-12);
  EXPECT_NEAR(FeatureBudgetFor(8256, 0).peak_threshold, 0.02 / 3, 1e-12);
  // Strictly between in between, and never falling as the photo grows.
  double previous = 0;
  for (int side = 320; side <= 9000; side += 40) {
    const FeatureBudget b = FeatureBudgetFor(side, 0);
    EXPECT_GE(b.peak_threshold, previous) << side;
    EXPECT_GE(b.max_features, 2048) << side;
    EXPECT_LE(b.max_features, 8192) << side;
    previous = b.peak_threshold;
  }
  EXPECT_GT(FeatureBudgetFor(1024, 0).peak_threshold, 0.002);
  EXPECT_LT(FeatureBudgetFor(1024, 0).peak_threshold, 0.02 / 3);
}

TEST(FeatureBudget, SiftRunsAtTheWorkingSizeNotTheFullPhoto) {
  const FeatureBudget big = FeatureBudgetFor(6000, 0);  // a 24 MP photo
  EXPECT_EQ(big.working_size, kDefaultWorkingSize);
  EXPECT_EQ(big.max_features, 8192);
  EXPECT_EQ(FeatureBudgetFor(6000, 1600).working_size, 1600);
  EXPECT_EQ(FeatureBudgetFor(320, 1600).working_size, 320);  // never upscaled
  const std::vector<std::string> args = FeatureBudgetFor(6000, 1600).ColmapArgs();
  ASSERT_EQ(args.size(), 6u);
  EXPECT_EQ(args[0], "--SiftExtraction.max_image_size");
  EXPECT_EQ(args[1], "1600");
  EXPECT_NE(FeatureBudgetFor(6000, 1600).Describe().find("1600 px"), std::string::npos);
}

TEST(FeatureBudget, AStarvedBudgetHalvesItsThresholdDownToTheSmallPhotoOne) {
  const FeatureBudget big = FeatureBudgetFor(4000, 0);  // 2000 px, 0.0067, 8192
  EXPECT_FALSE(LowerThresholdIfStarved(big, 2048)) << "a quarter of the cap is enough";
  const std::optional<FeatureBudget> second = LowerThresholdIfStarved(big, 810);
  ASSERT_TRUE(second);
  EXPECT_NEAR(second->peak_threshold, 0.5 * big.peak_threshold, 1e-12);
  EXPECT_EQ(second->max_features, big.max_features);
  EXPECT_EQ(second->working_size, big.working_size);
  const std::optional<FeatureBudget> third = LowerThresholdIfStarved(*second, 900);
  ASSERT_TRUE(third);
  EXPECT_DOUBLE_EQ(third->peak_threshold, 0.002) << "never below the small-photo threshold";
  EXPECT_FALSE(LowerThresholdIfStarved(*third, 900)) << "at the floor: nothing more to try";
  EXPECT_FALSE(LowerThresholdIfStarved(FeatureBudgetFor(320, 0), 100)) << "small photos start at the floor";
}

TEST(FeatureBudget, RejectsNonsense) {
  EXPECT_THROW(FeatureBudgetFor(0, 0), Error);
  EXPECT_THROW(FeatureBudgetFor(100, -1), Error);
}

}  // namespace
}  // namespace ulr
