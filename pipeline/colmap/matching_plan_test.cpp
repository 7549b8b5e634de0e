#include "pipeline/colmap/matching_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace ulr {
namespace {

std::string Name(int i) { return "IMG_" + std::to_string(i) + ".JPG"; }  // unpadded: natural order matters

bool Has(const MatchingPlan& plan, const std::string& a, const std::string& b) {
  return std::any_of(plan.pairs.begin(), plan.pairs.end(), [&](const auto& p) {
    return (p.first == a && p.second == b) || (p.first == b && p.second == a);
  });
}

TEST(MatchingPlan, NaturalOrderReadsDigitRunsAsNumbers) {
  EXPECT_TRUE(NaturalLess("IMG_9.JPG", "IMG_10.JPG"));
  EXPECT_FALSE(NaturalLess("IMG_10.JPG", "IMG_9.JPG"));
  EXPECT_TRUE(NaturalLess("a2b", "a10"));
  EXPECT_TRUE(NaturalLess("ring1_9", "ring2_1"));
  EXPECT_FALSE(NaturalLess("x", "x"));
  EXPECT_NE(NaturalLess("x7", "x007"), NaturalLess("x007", "x7"));  // a strict order, not equal
  EXPECT_TRUE(NaturalLess("x99999999999999999999998", "x99999999999999999999999"));  // beyond 64 bits
}

// A ring of 40 photos where each overlaps its 4 nearest on either side: the first pass
// (its inliers falling with the angle apart) picks those, and nothing across the ring.
TEST(MatchingPlan, KeepsEachPhotosStrongestPartnersAndItsCaptureNeighbours) {
  const int n = 40;
  std::vector<std::string> photos;
  ColmapViewGraph graph;
  for (int i = 0; i < n; ++i) photos.push_back(Name(i));
  for (int i = 0; i < n; ++i) {
    for (int d = 1; d <= 4; ++d) graph.pairs.push_back({Name(i), Name((i + d) % n), 400 - 80 * d});
  }
  graph.pairs.push_back({Name(0), Name(20), 10});  // below min_inliers: a chance match, not a partner
  MatchingPlanOptions options;
  options.strongest_partners = 4;
  options.order_neighbours = 2;
  const MatchingPlan plan = PlanMatchingPairs(photos, graph, options);
  std::set<std::pair<std::string, std::string>> unique(plan.pairs.begin(), plan.pairs.end());
  EXPECT_EQ(unique.size(), plan.pairs.size()) << "a pair planned twice";
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(Has(plan, Name(i), Name((i + 1) % n))) << i;
    EXPECT_TRUE(Has(plan, Name(i), Name((i + 2) % n))) << i;
  }
  EXPECT_TRUE(Has(plan, Name(39), Name(0))) << "the ring closes";
  EXPECT_FALSE(Has(plan, Name(0), Name(20)));
  // Each photo's 4 strongest are its +-1 and +-2 neighbours: n*2 pairs in all.
  EXPECT_EQ(plan.pairs.size(), static_cast<size_t>(2 * n));
  EXPECT_LT(plan.pairs.size(), static_cast<size_t>(n * (n - 1) / 2) / 5);
  EXPECT_EQ(plan.isolated_photos, 0);
}

TEST(MatchingPlan, CaptureOrderAddsWhatTheFirstPassMissed) {
  std::vector<std::string> photos;
  ColmapViewGraph graph;
  for (int i = 0; i < 12; ++i) photos.push_back(Name(i));
  // A first pass that linked every photo to 0..2 only.
  for (int i = 3; i < 12; ++i) {
    for (int j = 0; j < 3; ++j) graph.pairs.push_back({Name(i), Name(j), 100});
  }
  const MatchingPlan plan = PlanMatchingPairs(photos, graph);
  EXPECT_TRUE(Has(plan, Name(7), Name(8)));
  EXPECT_TRUE(Has(plan, Name(7), Name(9)));
  EXPECT_GT(plan.from_order, 0);
}

// Photo 10 has no first-pass partner, only weak pairs (glossy: a few inliers each): it
// gets a second look, its weak pairs and six capture neighbours either side at full
// features, not every photo. Only if that finds too few partners too, every photo.
TEST(MatchingPlan, APhotoTheFirstPassCouldNotPlaceGetsASecondLookBeforeEveryPhoto) {
  std::vector<std::string> photos;
  ColmapViewGraph graph;
  const int n = 40;
  for (int i = 0; i < n; ++i) photos.push_back(Name(i));
  for (int i = 0; i + 1 < n; ++i) {
    for (int d = 1; d <= 3 && i + d < n; ++d) {
      if (i != 10 && i + d != 10) graph.pairs.push_back({Name(i), Name(i + d), 200});
    }
  }
  graph.pairs.push_back({Name(10), Name(25), 9});  // weak, across the ring (another elevation)
  graph.pairs.push_back({Name(10), Name(31), 4});
  MatchingPlan plan = PlanMatchingPairs(photos, graph);
  ASSERT_EQ(plan.second_look, std::vector<std::string>{Name(10)});
  EXPECT_TRUE(Has(plan, Name(10), Name(25)));
  EXPECT_TRUE(Has(plan, Name(10), Name(31)));
  for (int d = 1; d <= 6; ++d) {
    EXPECT_TRUE(Has(plan, Name(10), Name(10 + d))) << d;
    EXPECT_TRUE(Has(plan, Name(10), Name(10 - d))) << d;
  }
  EXPECT_FALSE(Has(plan, Name(10), Name(20))) << "not every photo yet";
  EXPECT_EQ(plan.isolated_photos, 0);

  // The full features found it partners: nothing more to match.
  ColmapViewGraph found;
  for (const int j : {9, 11, 25}) found.pairs.push_back({Name(10), Name(j), 80});
  MatchingPlan placed = plan;
  EXPECT_TRUE(EveryPairForTheStillStarved(photos, found, placed).empty());
  EXPECT_EQ(placed.isolated_photos, 0);
  // They found two, under min_partners: now every photo, each pair once.
  found.pairs.pop_back();
  const size_t before = plan.pairs.size();
  const auto added = EveryPairForTheStillStarved(photos, found, plan);
  EXPECT_EQ(plan.isolated_photos, 1);
  EXPECT_EQ(plan.pairs.size(), before + added.size());
  for (int j = 0; j < n; ++j) {
    if (j != 10) {
      EXPECT_TRUE(Has(plan, Name(10), Name(j))) << j;
    }
  }
  std::set<std::pair<std::string, std::string>> unique;
  for (const auto& [a, b] : plan.pairs) EXPECT_TRUE(unique.insert({std::min(a, b), std::max(a, b)}).second) << a << " " << b;
  EXPECT_NE(plan.Describe(photos.size()).find("1 photos with too few first-pass partners given a second look (1 of them "
                                              "then with every photo)"),
            std::string::npos)
      << plan.Describe(photos.size());
  const std::string list = PairListText(plan);
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), static_cast<long>(plan.pairs.size()));
}

}  // namespace
}  // namespace ulr
