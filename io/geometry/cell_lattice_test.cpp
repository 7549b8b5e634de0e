#include "io/geometry/cell_lattice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "io/core/error.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

TEST(CellLattice, CoversTheBoxAndFindsCells) {
  const CellLattice lattice = CellLattice::Covering({Vector3d(0, 0, 0), Vector3d(1.0, 0.5, 0.0)}, 0.3);
  EXPECT_EQ(lattice.size, Eigen::Vector3i(4, 2, 1));  // ceil(1 / 0.3), ceil(0.5 / 0.3), at least 1
  EXPECT_EQ(lattice.CellCount(), 8u);
  EXPECT_EQ(lattice.CellOf(Vector3d(0.65, 0.31, 0)), Eigen::Vector3i(2, 1, 0));
  EXPECT_EQ(lattice.CellOf(Vector3d(-0.1, 0, 0)), Eigen::Vector3i(-1, 0, 0));  // outside stays outside
  EXPECT_EQ(lattice.ClampedCellOf(Vector3d(-0.1, 9, 0)), Eigen::Vector3i(0, 1, 0));
  EXPECT_EQ(lattice.Index(3, 1, 0), 7u);
  EXPECT_THROW(CellLattice::Covering({Vector3d::Zero(), Vector3d::Ones()}, 0.0), Error);
}

TEST(CellBuckets, EveryItemIsInEachCellOfItsRange) {
  const CellLattice lattice = CellLattice::Covering({Vector3d::Zero(), Vector3d(3, 3, 3)}, 1.0);
  // Item i spans cells (i, 0, 0) .. (2, i, 0).
  const CellBuckets buckets(lattice, 3, [](size_t i) {
    const int k = static_cast<int>(i);
    return std::pair{Eigen::Vector3i(k, 0, 0), Eigen::Vector3i(2, k, 0)};
  });
  EXPECT_EQ(std::vector<uint32_t>(buckets.Items(2, 0, 0).begin(), buckets.Items(2, 0, 0).end()),
            (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(buckets.Items(0, 0, 0).size(), 1u);
  EXPECT_EQ(buckets.Items(2, 2, 0).size(), 1u);
  EXPECT_TRUE(buckets.Items(0, 1, 0).empty());
  EXPECT_TRUE(buckets.Items(1, 1, 1).empty());
}

// Against a brute-force search, with queries inside, outside and on the box's faces.
TEST(PointBuckets, AnswersAsABruteForceSearchWould) {
  std::mt19937_64 engine(7);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  std::vector<Vector3d> points;
  for (int i = 0; i < 400; ++i) points.emplace_back(coordinate(engine), coordinate(engine), 0.5 * coordinate(engine));
  points.emplace_back(1.0, 1.0, 0.5);  // exactly on the far corner of the box
  for (const double radius : {0.01, 0.07, 0.3}) {
    const PointBuckets buckets(points, radius, /*max_cells_along=*/8);  // cells wider than small radii
    for (int q = 0; q < 2000; ++q) {
      const Vector3d query = 1.3 * Vector3d(coordinate(engine), coordinate(engine), coordinate(engine));
      std::vector<uint32_t> within;
      std::optional<uint32_t> nearest;
      for (uint32_t i = 0; i < points.size(); ++i) {
        const double d2 = (points[i] - query).squaredNorm();
        if (d2 >= radius * radius) continue;
        within.push_back(i);
        if (!nearest || d2 < (points[*nearest] - query).squaredNorm()) nearest = i;
      }
      ASSERT_EQ(buckets.AnyWithin(query), !within.empty()) << "radius " << radius << " query " << query.transpose();
      ASSERT_EQ(buckets.NearestWithin(query), nearest) << "radius " << radius << " query " << query.transpose();
      std::vector<uint32_t> found = buckets.AllWithin(query);
      std::sort(found.begin(), found.end());
      ASSERT_EQ(found, within) << "radius " << radius << " query " << query.transpose();
    }
    EXPECT_TRUE(buckets.AnyWithin(Vector3d(1.0 + 0.5 * radius, 1.0, 0.5)));
  }
  const std::vector<Vector3d> none;
  EXPECT_FALSE(PointBuckets(none, 1.0).AnyWithin(Vector3d::Zero()));
  EXPECT_FALSE(PointBuckets(none, 1.0).NearestWithin(Vector3d::Zero()));
}

}  // namespace
}  // namespace ulr
