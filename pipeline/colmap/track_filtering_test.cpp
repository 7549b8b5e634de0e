#include "pipeline/colmap/track_filtering.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "pipeline/colmap/camera_model_selection.h"

namespace ulr {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Twelve photos on a ring at 4 units round the origin, looking at it.
ColmapModel Ring() {
  ColmapModel model;
  model.cameras[1] = {1, {CameraModelId::kSimpleRadial, 320, 240, {300.0, 160.0, 120.0, -0.05}}};
  for (uint32_t i = 1; i <= 12; ++i) {
    const double a = 2 * std::numbers::pi * i / 12;
    ColmapImage image;
    image.image_id = i;
    image.camera_id = 1;
    image.name = "photo_" + std::to_string(i) + ".png";
    image.SetCamFromWorld(LookAt(Vector3d(4 * std::cos(a), 4 * std::sin(a), 0.5), Vector3d::Zero(), Vector3d::UnitZ()));
    model.images[i] = image;
  }
  return model;
}

// Adds a point seen by `images`, each observation off by `noise` px (random direction)
// plus `offset` px along x for the images in `outlying`.
uint64_t AddPoint(ColmapModel& model, const Vector3d& xyz, const std::vector<uint32_t>& images, double noise,
                  std::mt19937& rng, const std::set<uint32_t>& outlying = {}, double offset = 0.0) {
  const uint64_t id = model.points3D.size() + 1;
  ColmapPoint3D point;
  point.point3D_id = id;
  point.xyz = xyz;
  std::normal_distribution<double> gauss(0.0, noise);
  for (const uint32_t i : images) {
    ColmapImage& image = model.images.at(i);
    Vector2d xy = ImageFromCamera(model.cameras.at(1).intrinsics, image.CamFromWorld() * xyz);
    xy += Vector2d(gauss(rng), gauss(rng));
    if (outlying.contains(i)) xy.x() += offset;
    image.points2D.push_back({xy, id});
    point.track.push_back({i, static_cast<uint32_t>(image.points2D.size() - 1)});
  }
  model.points3D[id] = point;
  return id;
}

// Every track element points at a 2-D point that points back, and no 2-D point points
// at a point that is gone or does not hold it.
void ExpectLinksConsistent(const ColmapModel& model) {
  size_t linked = 0;
  for (const auto& [id, image] : model.images)
    for (uint32_t k = 0; k < image.points2D.size(); ++k) {
      const uint64_t p = image.points2D[k].point3D_id;
      if (p == kInvalidPoint3DId) continue;
      ++linked;
      ASSERT_TRUE(model.points3D.contains(p)) << image.name << " links to dropped point " << p;
      const auto& track = model.points3D.at(p).track;
      EXPECT_TRUE(std::any_of(track.begin(), track.end(), [&](const ColmapTrackElement& t) {
        return t.image_id == id && t.point2D_idx == k;
      }));
    }
  size_t elements = 0;
  for (const auto& [id, point] : model.points3D) {
    for (const ColmapTrackElement& t : point.track) {
      ++elements;
      EXPECT_EQ(model.images.at(t.image_id).points2D.at(t.point2D_idx).point3D_id, id);
    }
  }
  EXPECT_EQ(linked, elements);
}

TEST(TrackFiltering, DropsOutliersShortTracksAndNarrowRays) {
  ColmapModel model = Ring();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::set<uint64_t> good, two_view;
  for (int n = 0; n < 300; ++n) {
    good.insert(AddPoint(model, Vector3d(u(rng), u(rng), u(rng)), {1, 2, 3, 4, 5}, 0.2, rng));
  }
  // 40 points each with one observation 3 px off (a highlight that slid): the rest stays.
  for (int n = 0; n < 40; ++n) good.insert(AddPoint(model, Vector3d(u(rng), u(rng), u(rng)), {6, 7, 8, 9}, 0.2, rng, {7}, 3.0));
  for (int n = 0; n < 30; ++n) two_view.insert(AddPoint(model, Vector3d(u(rng), u(rng), u(rng)), {10, 11}, 0.2, rng));
  // Far beyond the object along photo 3's axis: three rays within a fraction of a degree.
  const Vector3d axis = -CameraCenter(model.images.at(3).CamFromWorld()).normalized();
  const uint64_t far = AddPoint(model, 2000.0 * axis, {2, 3, 4}, 0.2, rng);

  const double rms_before = ReprojectionRms(model);
  const TrackFilterReport report = FilterTracks(model);
  EXPECT_NEAR(report.rms_before_px, rms_before, 1e-12);
  EXPECT_GE(report.threshold_px, 0.5);
  EXPECT_EQ(report.observations_dropped, 40u) << "exactly the 3-px observations (noise 0.2 px stays)";
  EXPECT_EQ(report.points_dropped, 31u);
  EXPECT_EQ(report.points_kept, good.size());
  for (const uint64_t id : good) {
    ASSERT_TRUE(model.points3D.contains(id));
    for (const ColmapTrackElement& t : model.points3D.at(id).track) EXPECT_NE(t.image_id, 7u);
  }
  for (const uint64_t id : two_view) EXPECT_FALSE(model.points3D.contains(id));
  EXPECT_FALSE(model.points3D.contains(far));
  EXPECT_LT(report.rms_after_px, 0.35) << "what is left is the 0.2 px noise";
  ExpectLinksConsistent(model);
  EXPECT_NE(report.Describe().find("40 observations off by more than"), std::string::npos) << report.Describe();
}

TEST(TrackFiltering, TheThresholdFollowsTheModelsOwnError) {
  // Photos measured at 4x the size (features found at a quarter of it): noise and
  // outliers scale, and the same observations go.
  for (const double scale : {1.0, 4.0}) {
    ColmapModel model = Ring();
    model.cameras[1].intrinsics.params = {300.0 * scale, 160.0 * scale, 120.0 * scale, -0.05};
    model.cameras[1].intrinsics.width = static_cast<int>(320 * scale);
    model.cameras[1].intrinsics.height = static_cast<int>(240 * scale);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int n = 0; n < 200; ++n) AddPoint(model, Vector3d(u(rng), u(rng), u(rng)), {1, 2, 3, 4}, 0.3 * scale, rng);
    for (int n = 0; n < 20; ++n) {
      AddPoint(model, Vector3d(u(rng), u(rng), u(rng)), {1, 2, 3, 4}, 0.3 * scale, rng, {2}, 4.0 * scale);
    }
    const TrackFilterReport report = FilterTracks(model);
    EXPECT_NEAR(report.threshold_px / scale, 2.0 * report.rms_before_px / scale, 1e-9);
    EXPECT_GE(report.observations_dropped, 20u) << "scale " << scale;
    EXPECT_LE(report.observations_dropped, 30u) << "scale " << scale << ": a few noisy inliers at most";
    EXPECT_EQ(report.points_dropped, 0u);
  }
}

}  // namespace
}  // namespace ulr
