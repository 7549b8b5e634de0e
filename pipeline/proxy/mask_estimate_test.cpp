#include "pipeline/proxy/mask_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <random>

#include "io/core/error.h"
#include "io/geometry/camera_model.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "pipeline/progress.h"
#include "pipeline/proxy/parallel_for.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

struct Sphere {
  Vector3d center;
  double radius;
};

// An object that is not convex in its photos: a ball and a small one beside it, with a
// gap between them that the outline of its points spans. The room: a far sphere.
const Sphere kBall{Vector3d::Zero(), 1.0};
const Sphere kSatellite{Vector3d(2.0, 0, 0), 0.4};
constexpr double kRoomRadius = 8.0;

// Nearest hit along the ray from `origin` (unit `dir`), if any.
std::optional<double> Hit(const Sphere& s, const Vector3d& origin, const Vector3d& dir) {
  const Vector3d oc = origin - s.center;
  const double b = oc.dot(dir);
  const double disc = b * b - (oc.squaredNorm() - s.radius * s.radius);
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t > 1e-9) return t;
  return std::nullopt;
}

// Where a ray from inside the sphere leaves it.
double Exit(const Sphere& s, const Vector3d& origin, const Vector3d& dir) {
  const Vector3d oc = origin - s.center;
  const double b = oc.dot(dir);
  return -b + std::sqrt(std::max(0.0, b * b - (oc.squaredNorm() - s.radius * s.radius)));
}

std::optional<double> HitObject(const Vector3d& origin, const Vector3d& dir) {
  const std::optional<double> a = Hit(kBall, origin, dir), b = Hit(kSatellite, origin, dir);
  if (a && b) return std::min(*a, *b);
  return a ? a : b;
}

// Dots on a lattice of directions, some in colours the object wears too: the colour
// models must tell them apart by more than one colour.
Vector3d Dots(const Vector3d& dir, double cells, const std::vector<Vector3d>& palette, const Vector3d& base) {
  const double u = std::atan2(dir.y(), dir.x()) / M_PI * cells, v = std::asin(std::clamp(dir.z(), -1.0, 1.0)) / M_PI * cells;
  const double cu = std::floor(u), cv = std::floor(v);
  const uint32_t hash = static_cast<uint32_t>(cu * 73856093.0) ^ static_cast<uint32_t>(cv * 19349663.0 + 7.0);
  const double fu = u - cu - 0.5, fv = v - cv - 0.5;
  if (hash % 3 == 0 && fu * fu + fv * fv < 0.09) return palette[(hash / 3) % palette.size()];
  return base;
}

Vector3d RoomColour(const Vector3d& point) {
  const Vector3d dir = point.normalized();
  const double stripes = 0.55 + 0.12 * std::sin(14.0 * dir.z() + 3.0 * std::sin(5.0 * std::atan2(dir.y(), dir.x())));
  return Dots(dir, 18, {{0.9, 0.6, 0.8}, {0.5, 0.7, 0.95}, {0.95, 0.9, 0.5}, {0.6, 0.9, 0.6}},
              Vector3d::Constant(stripes));
}

Vector3d ObjectColour(const Vector3d& point, const Vector3d& normal) {
  const double light = 0.35 + 0.65 * std::max(0.0, normal.dot(Vector3d(0.3, -0.5, 0.8).normalized()));
  return light * Dots(point.normalized(), 10, {{0.3, 0.6, 0.55}, {0.5, 0.7, 0.95}, {0.6, 0.6, 0.6}},
                      Vector3d(0.55, 0.35, 0.25));
}

struct Capture {
  ColmapModel model;
  std::vector<uint64_t> object, room;
  std::vector<Image> silhouettes;  // exact, per image in model order
};

// Photos from a ring around the object; points on the object and the room, each seen
// (a feature) by the photos that see it unoccluded.
Capture CaptureOf(const fs::path& photos, int width = 160, int height = 120) {
  Capture c;
  c.model.cameras[1] = {1, {CameraModelId::kPinhole, width, height, {150.0, 150.0, 0.5 * width, 0.5 * height}}};
  const CameraIntrinsics& camera = c.model.cameras[1].intrinsics;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const auto on_sphere = [&](const Sphere& s) {
    Vector3d d(normal(rng), normal(rng), normal(rng));
    return Vector3d(s.center + s.radius * d.normalized());
  };
  uint64_t next_id = 1;
  for (int i = 0; i < 500; ++i) {
    c.model.points3D[next_id] = {next_id, on_sphere(i < 400 ? kBall : kSatellite), {0, 0, 0}, 0.5, {}};
    c.object.push_back(next_id++);
  }
  for (int i = 0; i < 600; ++i) {
    c.model.points3D[next_id] = {next_id, on_sphere({Vector3d::Zero(), kRoomRadius}), {0, 0, 0}, 0.5, {}};
    c.room.push_back(next_id++);
  }
  fs::create_directories(photos);
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * M_PI * i / 6 + 0.3;
    const Vector3d eye(4.5 * std::cos(a), 4.5 * std::sin(a), 1.2);
    const Rigid3 cam = LookAt(eye, Vector3d(0.5, 0, 0), Vector3d::UnitZ());
    ColmapImage image;
    image.image_id = static_cast<uint32_t>(i + 1);
    image.camera_id = 1;
    image.name = "photo_" + std::to_string(i) + ".png";
    image.SetCamFromWorld(cam);
    Image photo(width, height, 3), silhouette(width, height, 1);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const Eigen::Vector2d ray = CameraFromImage(camera, Eigen::Vector2d(x + 0.5, y + 0.5));
        const Vector3d dir = (cam.rotation.transpose() * Vector3d(ray.x(), ray.y(), 1.0)).normalized();
        Vector3d colour;
        if (const std::optional<double> t = HitObject(eye, dir)) {
          const Vector3d p = eye + *t * dir;
          const std::optional<double> ball = Hit(kBall, eye, dir);
          const Sphere& s = ball && *ball == *t ? kBall : kSatellite;
          colour = ObjectColour(p, (p - s.center).normalized());
          silhouette.at(x, y, 0) = 1.0f;
        } else {
          colour = RoomColour(eye + Exit({Vector3d::Zero(), kRoomRadius}, eye, dir) * dir);
        }
        for (int k = 0; k < 3; ++k) photo.at(x, y, k) = static_cast<float>(colour[k]);
      }
    }
    WriteImage(photos / image.name, photo);
    // Features: the points this photo sees, not hidden by the object.
    for (auto& [id, point] : c.model.points3D) {
      const Vector3d in_cam = cam * point.xyz;
      if (in_cam.z() <= 0) continue;
      const Eigen::Vector2d xy = ImageFromCamera(camera, in_cam);
      if (xy.x() < 0 || xy.y() < 0 || xy.x() >= width || xy.y() >= height) continue;
      const Vector3d to_point = point.xyz - eye;
      const std::optional<double> t = HitObject(eye, to_point.normalized());
      if (t && *t < to_point.norm() - 1e-6) continue;  // hidden
      point.track.push_back({image.image_id, static_cast<uint32_t>(image.points2D.size())});
      image.points2D.push_back({xy, id});
    }
    c.model.images[image.image_id] = image;
    c.silhouettes.push_back(silhouette);
  }
  return c;
}

struct Agreement {
  double precision = 0, recall = 0;
};

Agreement Compare(const Image& estimate, const Image& truth) {
  double both = 0, estimated = 0, actual = 0;
  for (int y = 0; y < truth.height; ++y) {
    for (int x = 0; x < truth.width; ++x) {
      const bool e = estimate.at(x, y, 0) > 0.5f, t = truth.at(x, y, 0) > 0.5f;
      both += e && t;
      estimated += e;
      actual += t;
    }
  }
  return {both / std::max(1.0, estimated), both / std::max(1.0, actual)};
}

TEST(MaskEstimate, SegmentsAnObjectFromItsPointsAndTheRoomsInEveryPhoto) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const Capture capture = CaptureOf(tmp / "photos");
  MaskEstimateOptions options;
  options.threads = 2;
  const EstimatedMasks masks =
      EstimateObjectMasks(capture.model, tmp / "photos", capture.object, capture.room, tmp / "masks", options);
  EXPECT_EQ(masks.photos, 6u);
  EXPECT_EQ(masks.seeded_only, 0u);
  std::cout << masks.Describe() << "\n";
  // No rounds of GrabCut: the outline of the points alone, which spans the gap.
  options.iterations = 0;
  EstimateObjectMasks(capture.model, tmp / "photos", capture.object, capture.room, tmp / "outline", options);
  size_t i = 0, gap_views = 0;
  for (const auto& [id, image] : capture.model.images) {
    const fs::path file = tmp / "masks" / (image.name + ".png");
    ASSERT_EQ(FindMask(tmp / "masks", image.name)->file, file) << "COLMAP's layout: NAME.png";
    const Agreement a = Compare(ReadMask(file), capture.silhouettes[i]);
    const Agreement outline = Compare(ReadMask(tmp / "outline" / (image.name + ".png")), capture.silhouettes[i]);
    ++i;
    std::cout << image.name << ": precision " << a.precision << ", recall " << a.recall
              << " (the points' outline: " << outline.precision << ", " << outline.recall << ")\n";
    EXPECT_GT(a.precision, 0.96) << image.name;
    EXPECT_GT(a.recall, 0.96) << image.name;
    if (outline.precision < 0.9) {
      ++gap_views;
      EXPECT_GT(a.precision, outline.precision + 0.05) << image.name << ": the colour models cut the gap out";
    }
  }
  EXPECT_GE(gap_views, 2u) << "the capture has views that see the gap between the balls";
  EXPECT_GT(masks.median_hull_share, 0.5);
  EXPECT_LT(masks.median_hull_share, 1.0);
}

TEST(MaskEstimate, PhotosWithTooFewPointsAreLeftWholeAndWrongSizesNamed) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  Capture capture = CaptureOf(tmp / "photos", 80, 60);
  // Only a handful of object points: no outline to seed from, so nothing is cut away.
  const std::vector<uint64_t> few(capture.object.begin(), capture.object.begin() + 5);
  const EstimatedMasks masks = EstimateObjectMasks(capture.model, tmp / "photos", few, capture.room, tmp / "few");
  EXPECT_EQ(masks.seeded_only, masks.photos);
  EXPECT_DOUBLE_EQ(ObjectFraction(ReadMask(tmp / "few/photo_0.png.png")), 1.0);

  WriteImage(tmp / "photos/photo_3.png", Image(40, 30, 3));
  try {
    EstimateObjectMasks(capture.model, tmp / "photos", capture.object, capture.room, tmp / "masks");
    FAIL() << "a photo of the wrong size must be refused";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("photo_3.png"), std::string::npos) << what;
    EXPECT_NE(what.find("40x30"), std::string::npos) << what;
  }
}

TEST(ParallelFor, RethrowsTheFirstErrorAfterEveryThreadStops) {
  std::vector<int> seen(100, 0);
  EXPECT_THROW(ParallelFor(seen.size(), 3,
                           [&](size_t i) {
                             if (i == 10) throw Error("item 10");
                             seen[i] = 1;
                           }),
               Error);
  EXPECT_EQ(seen[10], 0);
  ParallelFor(seen.size(), 3, [&](size_t i) { seen[i] = 2; });
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 2), 100);
}

}  // namespace
}  // namespace ulr
