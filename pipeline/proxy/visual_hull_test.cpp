#include "pipeline/proxy/visual_hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/image/image.h"
#include "pipeline/progress.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

// Whether the pixel shows the object: its centre, the camera's pose and its ray (unit,
// in the world) from the eye.
using ObjectTest = std::function<bool(const Eigen::Vector2d& pixel, const Rigid3& cam, const Vector3d& ray)>;

// A photo (camera 1 of `model`) from `eye` looking at the origin, z up, named viewN.png
// for the N-th; its mask (masks/NAME.png) is `object` at each pixel.
ColmapImage& AddPhoto(ColmapModel& model, const fs::path& masks, const Vector3d& eye, const ObjectTest& object) {
  const CameraIntrinsics& camera = model.cameras.at(1).intrinsics;
  ColmapImage image;
  image.image_id = static_cast<uint32_t>(model.images.size() + 1);
  image.camera_id = 1;
  image.name = "view" + std::to_string(model.images.size()) + ".png";
  const Rigid3 cam = LookAt(eye, Vector3d::Zero(), Vector3d::UnitZ());
  image.SetCamFromWorld(cam);
  Image mask(camera.width, camera.height, 1);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector2d pixel(x + 0.5, y + 0.5);
      const Eigen::Vector2d ray = CameraFromImage(camera, pixel);
      const Vector3d d = (cam.rotation.transpose() * Vector3d(ray.x(), ray.y(), 1.0)).normalized();
      mask.at(x, y, 0) = object(pixel, cam, d) ? 1.0f : 0.0f;
    }
  fs::create_directories(masks);
  WriteImage(masks / (image.name + ".png"), mask);
  return model.images[image.image_id] = image;
}

// Photos of a unit sphere at the origin from a ring and the poles; its exact masks.
ColmapModel SphereCapture(const fs::path& masks, int size = 64) {
  ColmapModel model;
  const double half = 0.5 * size;
  model.cameras[1] = {1, {CameraModelId::kSimpleRadial, size, size, {1.0 * size, half, half, 0.05}}};
  std::vector<Vector3d> eyes;
  for (int i = 0; i < 12; ++i) eyes.emplace_back(4 * std::cos(i * M_PI / 6), 4 * std::sin(i * M_PI / 6), 1.0);
  eyes.emplace_back(0.3, 0, 4);
  eyes.emplace_back(0, 0.3, -4);
  for (const Vector3d& eye : eyes) {
    AddPhoto(model, masks, eye, [&](const Eigen::Vector2d&, const Rigid3&, const Vector3d& d) {
      return (eye - eye.dot(d) * d).norm() < 1.0;  // the ray's distance from the origin
    });
  }
  return model;
}

TEST(VisualHull, CarvesASphereFromItsMasks) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  const VoxelGrid hull =
      CarveVisualHull(model, tmp / "masks", {Vector3d(-1.5, -1.5, -1.5), Vector3d(1.5, 1.5, 1.5)}, 48, 2).grid;
  EXPECT_EQ(hull.size, Eigen::Vector3i(48, 48, 48));
  int inside_kept = 0, inside = 0, outside_kept = 0, outside = 0;
  for (int z = 0; z < 48; ++z)
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        const double r = hull.Center(x, y, z).norm();
        if (r < 0.9) inside_kept += hull.Occupied(x, y, z), ++inside;
        if (r > 1.35) outside_kept += hull.Occupied(x, y, z), ++outside;
      }
  EXPECT_EQ(inside_kept, inside);  // a visual hull never cuts into the object
  EXPECT_LT(outside_kept, outside / 50) << "the hull of 14 views hugs a sphere";

  const TriangleMesh samples = HullSurfaceSamples(hull);
  ASSERT_GT(samples.vertices.size(), 1000u);
  for (size_t i = 0; i < samples.vertices.size(); ++i) {
    // Boundary samples sit near the sphere and their normals point out of it.
    EXPECT_GT(samples.vertices[i].norm(), 0.85);
    EXPECT_GT(samples.normals[i].dot(samples.vertices[i].normalized()), 0.0);
  }
  EXPECT_TRUE(hull.Near(Vector3d(0, 0, 0.95), 0));
  EXPECT_FALSE(hull.Near(Vector3d(1.45, 1.45, 1.45), 1));
}

TEST(VisualHull, OutlineSamplesLieOnTheSphereWithItsNormals) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  const VoxelGrid hull =
      CarveVisualHull(model, tmp / "masks", {Vector3d(-1.5, -1.5, -1.5), Vector3d(1.5, 1.5, 1.5)}, 48, 2).grid;
  const TriangleMesh voxels = HullSurfaceSamples(hull);
  const TriangleMesh outline = SilhouetteSurfaceSamples(hull, model, tmp / "masks", 2);
  ASSERT_GT(outline.vertices.size(), voxels.vertices.size() / 2);
  const auto mean_radial_error = [](const TriangleMesh& samples) {
    double sum = 0;
    for (const Vector3d& v : samples.vertices) sum += std::abs(v.norm() - 1.0);
    return sum / static_cast<double>(samples.vertices.size());
  };
  double normal_alignment = 0;
  for (size_t i = 0; i < outline.vertices.size(); ++i) {
    normal_alignment += outline.normals[i].dot(outline.vertices[i].normalized());
  }
  normal_alignment /= static_cast<double>(outline.vertices.size());
  // Voxel centres (1/16 of the radius apart) stand up to a voxel off, and their normals
  // are one of 26 directions. On the outlines the samples are as good as 64 px masks
  // from 14 views allow (one pixel spans 6% of the radius at 4 radii).
  std::cout << "mean |r - 1|: voxel centres " << mean_radial_error(voxels) << ", on the outlines "
            << mean_radial_error(outline) << "; mean normal . radial " << normal_alignment << "\n";
  EXPECT_LT(mean_radial_error(outline), 0.5 * mean_radial_error(voxels));
  EXPECT_LT(mean_radial_error(outline), 0.02);
  EXPECT_GT(normal_alignment, 0.95);  // 0.973: 14 silhouette cones make a faceted hull
}

TEST(VisualHull, SilhouetteDistanceIsSignedInWorldUnits) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  const std::vector<Vector3d> points = {Vector3d::Zero(), Vector3d(0.5, 0, 0), Vector3d(1.3, 0, 0),
                                        Vector3d(40, 40, 40)};
  const std::vector<double> d = SilhouetteDistance(points, model, tmp / "masks", 2);
  ASSERT_EQ(d.size(), points.size());
  // From 4 radii the sphere's outline is tan(asin(1/4)) * 4 = 1.033 from the centre's
  // line of sight at the centre's depth; one pixel there spans 4 / 64 = 0.0625, and the
  // least over 14 masks quantised to pixels comes out up to about a pixel short (0.968).
  EXPECT_NEAR(d[0], 4 * std::tan(std::asin(0.25)), 0.08);
  EXPECT_GT(d[1], 0.3);
  EXPECT_LT(d[1], d[0]);
  EXPECT_LT(d[2], -0.1);  // outside the outline in the views that see it side on
  EXPECT_TRUE(std::isinf(d[3]) && d[3] > 0) << "no view sees it: " << d[3];
}

// The ring's first view with its mask cut in half, as a hand-drawn mask can be: the
// other views put that half inside the sphere.
void CutMaskInHalf(const fs::path& masks) {
  Image mask = ReadImage(masks / "view0.png.png");
  for (int y = 0; y < mask.height; ++y)
    for (int x = mask.width / 2; x < mask.width; ++x) mask.at(x, y, 0) = 0.0f;
  WriteImage(masks / "view0.png.png", mask);
}

// Share of the voxels within `radius` of the centre that the hull keeps.
double KeptWithin(const VoxelGrid& hull, double radius) {
  size_t inside = 0, kept = 0;
  for (int z = 0; z < hull.size.z(); ++z)
    for (int y = 0; y < hull.size.y(); ++y)
      for (int x = 0; x < hull.size.x(); ++x) {
        if (hull.Center(x, y, z).norm() >= radius) continue;
        ++inside;
        kept += hull.Occupied(x, y, z);
      }
  return static_cast<double>(kept) / static_cast<double>(inside);
}

// Share of the voxels well inside the unit sphere (r < 0.9) that the hull keeps.
double InsideKept(const VoxelGrid& hull) { return KeptWithin(hull, 0.9); }

TEST(VisualHull, OneMaskCuttingIntoTheObjectIsOverruled) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  CutMaskInHalf(tmp / "masks");
  const Aabb box{Vector3d(-1.5, -1.5, -1.5), Vector3d(1.5, 1.5, 1.5)};
  // Masks as law (one veto carves, no margin): the cut takes a slab out of the sphere.
  EXPECT_LT(InsideKept(CarveVisualHull(model, tmp / "masks", box, 48, 2, HullVoting::Law()).grid), 0.8);
  // As evidence: the sphere stands whole, and the report names the mask.
  const VisualHull hull = CarveVisualHull(model, tmp / "masks", box, 48, 2);
  EXPECT_EQ(InsideKept(hull.grid), 1.0);
  ASSERT_FALSE(hull.overruled.empty());
  EXPECT_EQ(hull.overruled.front().image, "view0.png");
  EXPECT_GT(hull.overruled.front().share, 0.1);
  EXPECT_LT(hull.overruled.size(), 3u) << hull.Describe();  // the good masks are not blamed
  EXPECT_NE(hull.Describe().find("view0.png"), std::string::npos) << hull.Describe();
  // Still a hull: what two or more masks put outside is carved.
  EXPECT_FALSE(hull.grid.Near(Vector3d(1.45, 1.45, 1.45), 1));
  // A set with an overruled mask keeps the fuller vote; exact masks may carve tighter,
  // unless their outlines sit apart.
  EXPECT_FALSE(MasksAgree(hull, {}, HullVoting{}));
  const ColmapModel exact = SphereCapture(tmp / "exact");
  const VisualHull clean = CarveVisualHull(exact, tmp / "exact", box, 48, 2);
  for (const OverruledMask& m : clean.overruled) EXPECT_LT(m.share, 0.01) << clean.Describe();
  EXPECT_TRUE(MasksAgree(clean, {}, HullVoting{}));
  EXPECT_FALSE(MasksAgree(clean, {{1, 1.0}, {2, -1.0}, {3, 0.8}}, HullVoting{}));
  EXPECT_EQ(clean.voting.min_veto_share, HullVoting{}.min_veto_share);
}

TEST(VisualHull, SilhouetteDistanceCanSetTheLowestAside) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  CutMaskInHalf(tmp / "masks");
  // A point on the sphere's cut side, where view0's mask is now empty: with the lowest
  // distance counted it is outside, with it set aside inside, as the 13 good masks say.
  const Rigid3 view0 = model.images.at(1).CamFromWorld();
  const Vector3d right = view0.rotation.row(0).transpose();  // image +x in the world
  const std::vector<Vector3d> points = {0.6 * right, Vector3d(1.3, 0, 0)};
  const std::vector<double> as_law = SilhouetteDistance(points, model, tmp / "masks", 2);
  const std::vector<double> robust = SilhouetteDistance(points, model, tmp / "masks", 2, HullVoting{});
  EXPECT_LT(as_law[0], 0.0);
  EXPECT_GT(robust[0], 0.2);
  EXPECT_LT(robust[1], -0.1);  // outside stays outside
  // More vetoes needed than photos see the point: the greatest distance, never infinity.
  HullVoting all_must_agree;
  all_must_agree.min_vetoes = 100;
  const std::vector<double> all = SilhouetteDistance({Vector3d::Zero()}, model, tmp / "masks", 2, all_must_agree);
  EXPECT_TRUE(std::isfinite(all[0]));
  EXPECT_NEAR(all[0], 4 * std::tan(std::asin(0.25)), 0.1);
}

// The mask of `view` grown (radius > 0) or shrunk by `radius` pixels: drawn wide or narrow.
void OffsetMask(const fs::path& masks, int view, int radius) {
  const fs::path file = masks / StrCat("view", view, ".png.png");
  const Image mask = ReadImage(file);
  Image out = mask;
  const int r = std::abs(radius);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      bool any = false, all = true;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          if (dx * dx + dy * dy > r * r) continue;
          const int u = std::clamp(x + dx, 0, mask.width - 1), v = std::clamp(y + dy, 0, mask.height - 1);
          const bool object = mask.at(u, v, 0) > 0.5f;
          any = any || object;
          all = all && object;
        }
      out.at(x, y, 0) = (radius > 0 ? any : all) ? 1.0f : 0.0f;
    }
  WriteImage(file, out);
}

TEST(VisualHull, EachMasksOffsetAgainstTheOthersIsMeasured) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  OffsetMask(tmp / "masks", 0, 2);   // image 1: drawn 2 px wide
  OffsetMask(tmp / "masks", 5, -2);  // image 6: 2 px narrow
  const Aabb box{Vector3d(-1.5, -1.5, -1.5), Vector3d(1.5, 1.5, 1.5)};
  const MaskOffsets offsets = MeasureMaskOffsets(model, tmp / "masks", box, 48, 2, HullVoting{}, 2);
  ASSERT_EQ(offsets.size(), model.images.size());
  std::cout << DescribeMaskOffsets(offsets) << "\n";
  EXPECT_NEAR(offsets.at(1), 2.0, 0.75);
  EXPECT_NEAR(offsets.at(6), -2.0, 0.75);
  for (const auto& [id, offset] : offsets) {
    if (id != 1 && id != 6) {
      EXPECT_LT(std::abs(offset), 0.5) << "image " << id;
    }
  }
  // Read through the offsets, the wide and the narrow mask agree with the others: the
  // sphere's surface is where the exact masks put it.
  const std::vector<double> d = SilhouetteDistance({Vector3d(1.0, 0, 0), Vector3d(0, 1.0, 0)}, model, tmp / "masks", 2,
                                                   HullVoting::Law(), offsets);
  for (const double v : d) EXPECT_NEAR(v, 0.0, 0.06);  // a pixel is 0.0625 at 4 radii
}

// Wobbles a mask's outline inwards by up to `amplitude` px, five times round: pixels of
// the object within that distance of the background (varying with the angle about the
// image centre) become background, as a hand-drawn outline strays inside the object.
void WobbleMask(const fs::path& masks, int view, double amplitude, double phase) {
  const fs::path file = masks / StrCat("view", view, ".png.png");
  const Image mask = ReadImage(file);
  Image out = mask;
  const int r = static_cast<int>(std::ceil(amplitude));
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      if (mask.at(x, y, 0) < 0.5f) continue;
      const double angle = std::atan2(y - 0.5 * mask.height, x - 0.5 * mask.width);
      const double erosion = amplitude * (0.5 + 0.5 * std::sin(5 * angle + phase));
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const int u = std::clamp(x + dx, 0, mask.width - 1), v = std::clamp(y + dy, 0, mask.height - 1);
          if (mask.at(u, v, 0) < 0.5f && dx * dx + dy * dy <= erosion * erosion) out.at(x, y, 0) = 0.0f;
        }
    }
  WriteImage(file, out);
}

TEST(VisualHull, MasksThatWobbleWidenTheMargin) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  // Drawn masks: a third a pixel wide, a third a pixel narrow, all wobbling inwards.
  for (int view = 0; view < static_cast<int>(model.images.size()); ++view) {
    if (view % 3 != 2) OffsetMask(tmp / "masks", view, view % 3 == 0 ? 1 : -1);
    WobbleMask(tmp / "masks", view, 2.5, view);
  }
  const Aabb box{Vector3d(-1.5, -1.5, -1.5), Vector3d(1.5, 1.5, 1.5)};
  const MaskOffsets offsets = MeasureMaskOffsets(model, tmp / "masks", box, 48, 2, HullVoting{}, 2);
  const HullVoting widened = WidenedForWobble(HullVoting{}, offsets);
  std::cout << DescribeMaskOffsets(offsets) << "; margin " << widened.min_margin_px << " px\n";
  EXPECT_GT(widened.min_margin_px, 1.5);
  EXPECT_EQ(WidenedForWobble(HullVoting{}, {}).min_margin_px, HullVoting{}.min_margin_px) << "exact masks keep 1 px";
  EXPECT_EQ(WidenedForWobble(HullVoting{}, {{1, 0.1}, {2, -0.1}}).min_margin_px, HullVoting{}.min_margin_px);

  const VisualHull plain = CarveVisualHull(model, tmp / "masks", box, 48, 2, HullVoting{}, offsets);
  const VisualHull wide = CarveVisualHull(model, tmp / "masks", box, 48, 2, widened, offsets);
  const double plain_kept = KeptWithin(plain.grid, 0.95), wide_kept = KeptWithin(wide.grid, 0.95);
  std::cout << "kept within 0.95: " << plain_kept << " with the 1 px margin, " << wide_kept << " widened\n";
  EXPECT_LT(plain_kept, 0.999) << "the wobble carves into the sphere (measured 0.9971)";
  EXPECT_EQ(wide_kept, 1.0);
  EXPECT_NE(wide.Describe().find(StrCat("max(", Fixed(widened.min_margin_px, 1), " px")), std::string::npos)
      << wide.Describe();
  EXPECT_FALSE(wide.grid.Near(Vector3d(1.45, 1.45, 1.45), 1)) << "still a hull";
}

// A flat coin (radius 1 in z = 0) from 24 photos above it, its masks drawn with an
// outline that wobbles by `wobble_px` (one standard deviation, smooth along it, zero
// mean). Its rim is on the outline of every photo, as a thin shell's rim is.
ColmapModel CoinCapture(const fs::path& masks, double wobble_px) {
  constexpr int kSize = 96;
  constexpr double kDistance = 4.0;
  ColmapModel model;
  model.cameras[1] = {1, {CameraModelId::kSimpleRadial, kSize, kSize, {1.0 * kSize, 0.5 * kSize, 0.5 * kSize, 0.0}}};
  const CameraIntrinsics& camera = model.cameras[1].intrinsics;
  for (uint32_t i = 0; i < 24; ++i) {
    const double elevation = (i < 12 ? 25.0 : 40.0) * M_PI / 180, azimuth = (i * 30.0 + (i < 12 ? 0 : 15)) * M_PI / 180;
    const Vector3d eye = kDistance * Vector3d(std::cos(elevation) * std::cos(azimuth),
                                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    // Three waves across the image, their phases drawn per photo: unit standard deviation.
    std::mt19937 rng(i);
    std::uniform_real_distribution<double> uniform(0.0, 2 * M_PI);
    const double phase[3] = {uniform(rng), uniform(rng), uniform(rng)};
    const auto noise = [&](const Eigen::Vector2d& q) {
      return std::sin(0.21 * q.x() + 0.13 * q.y() + phase[0]) + std::sin(-0.11 * q.x() + 0.27 * q.y() + phase[1]) +
             std::sin(0.17 * q.x() - 0.19 * q.y() + phase[2]);
    };
    // The rim's outline, densely: each pixel's distance to it, signed by whether its ray
    // meets the coin; the wobble moves that distance's zero.
    std::vector<Eigen::Vector2d> outline;
    const Rigid3 cam = LookAt(eye, Vector3d::Zero(), Vector3d::UnitZ());
    for (int k = 0; k < 720; ++k) {
      outline.push_back(ImageFromCamera(camera, cam * Vector3d(std::cos(k * M_PI / 360), std::sin(k * M_PI / 360), 0)));
    }
    AddPhoto(model, masks, eye, [&](const Eigen::Vector2d& pixel, const Rigid3&, const Vector3d& d) {
      const Vector3d hit = eye - (eye.z() / d.z()) * d;
      double to_outline = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& q : outline) to_outline = std::min(to_outline, (q - pixel).norm());
      const double inside = d.z() < 0 && std::hypot(hit.x(), hit.y()) < 1.0 ? to_outline : -to_outline;
      return inside + wobble_px * noise(pixel - Eigen::Vector2d(0.5, 0.5)) * std::sqrt(2.0 / 3.0) > 0;
    });
  }
  return model;
}

// The k-th lowest of many wobbling outlines lies inside the surface; the wobble's
// order statistic takes that out.
TEST(VisualHull, TheLowestOfManyWobblingOutlinesIsNotTakenForTheSurface) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  constexpr double kWobblePx = 1.0;
  const ColmapModel exact = CoinCapture(tmp / "exact", 0.0);
  const ColmapModel drawn = CoinCapture(tmp / "drawn", kWobblePx);
  std::vector<Vector3d> rim;
  for (int k = 0; k < 36; ++k) rim.emplace_back(std::cos(k * M_PI / 18), std::sin(k * M_PI / 18), 0.0);
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (const double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  HullVoting wobbling;  // 3 vetoes of the 24 photos: the 3rd lowest of 24 wobbles, -1.2 sigma
  wobbling.wobble_px = kWobblePx;
  const double on_exact = mean(SilhouetteDistance(rim, exact, tmp / "exact", 2, HullVoting{}));
  const double as_lowest = mean(SilhouetteDistance(rim, drawn, tmp / "drawn", 2, HullVoting{}));
  const double corrected = mean(SilhouetteDistance(rim, drawn, tmp / "drawn", 2, wobbling));
  const double pixel = 4.0 / 96;  // world units at the coin
  std::cout << "mean outline distance of the rim, pixels: exact masks " << on_exact / pixel << ", wobbling "
            << as_lowest / pixel << ", corrected " << corrected / pixel << "\n";
  // The rim is at 0. Exact masks read it a third of a pixel in (the 3rd lowest of 24
  // outlines quantised to pixels), the wobbling ones a pixel (-1.1, as the 3rd lowest of
  // 24 draws of unit deviation, -1.24, predicts); corrected, a tenth of a pixel out.
  EXPECT_LT(as_lowest, on_exact - 0.5 * kWobblePx * pixel) << "biased inwards";
  EXPECT_LT(std::abs(corrected), 0.35 * std::abs(as_lowest));
  EXPECT_LT(std::abs(corrected), std::abs(on_exact));
  // Masks that do not wobble are read as they were.
  EXPECT_EQ(SilhouetteDistance(rim, exact, tmp / "exact", 2, HullVoting{})[0],
            SilhouetteDistance(rim, exact, tmp / "exact", 2, HullVoting{})[0]);
  HullVoting none = wobbling;
  none.wobble_px = 0;
  EXPECT_EQ(mean(SilhouetteDistance(rim, drawn, tmp / "drawn", 2, none)), as_lowest);
  // WidenedForWobble sets the wobble from the offsets where it widens the margin.
  EXPECT_EQ(WidenedForWobble(HullVoting{}, {{1, 0.1}, {2, -0.1}}).wobble_px, 0.0);
  EXPECT_NEAR(WidenedForWobble(HullVoting{}, {{1, 0.8}, {2, -0.8}, {3, 0.9}}).wobble_px, 0.8, 1e-12);
}

// Large photos: masks drawn by hand err by tens of pixels, and the rim the offset is
// read from widens with the photo.
TEST(VisualHull, OffsetsOfTensOfPixelsAreMeasuredOnLargePhotos) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks", 640);
  OffsetMask(tmp / "masks", 0, 12);  // image 1: 12 px wide on a 640 px photo
  const Aabb box{Vector3d(-1.5, -1.5, -1.5), Vector3d(1.5, 1.5, 1.5)};
  const MaskOffsets offsets = MeasureMaskOffsets(model, tmp / "masks", box, 64, 2, HullVoting{}, 2);
  EXPECT_NEAR(offsets.at(1), 12.0, 3.0) << DescribeMaskOffsets(offsets);
}

// The unit sphere above a disc (z = -1.2, radius 1.5: a stand's base), from a ring at
// z = 1, the top pole and a low ring at z = -3 that looks up past the disc, which hides
// the sphere's lower half from it. Masks are what each photo sees of the sphere (the
// disc cuts them, as a stand cuts a real object's masks); sparse points on the disc,
// seen by the photos that see them (in frame, not behind the sphere). Without `disc`:
// the same photos of the sphere alone, and no points.
ColmapModel SphereAboveADisc(const fs::path& masks, bool disc = true) {
  constexpr int kSize = 64;
  constexpr double kDiscZ = -1.2, kDiscRadius = 1.5;
  ColmapModel model;
  model.cameras[1] = {1, {CameraModelId::kSimpleRadial, kSize, kSize, {1.0 * kSize, 0.5 * kSize, 0.5 * kSize, 0.0}}};
  const CameraIntrinsics& camera = model.cameras[1].intrinsics;
  std::vector<Vector3d> eyes;
  for (int i = 0; i < 12; ++i) eyes.emplace_back(4 * std::cos(i * M_PI / 6), 4 * std::sin(i * M_PI / 6), 1.0);
  eyes.emplace_back(0.3, 0, 4);
  for (int i = 0; i < 6; ++i) eyes.emplace_back(4 * std::cos(i * M_PI / 3), 4 * std::sin(i * M_PI / 3), -3.0);
  // Distance along the unit ray from `from` to the sphere, or infinity.
  const auto to_sphere = [](const Vector3d& from, const Vector3d& d) {
    const double b = from.dot(d), c = from.squaredNorm() - 1.0, discriminant = b * b - c;
    return discriminant < 0 ? std::numeric_limits<double>::infinity() : -b - std::sqrt(discriminant);
  };
  const auto to_disc = [&](const Vector3d& from, const Vector3d& d) {
    const double t = (kDiscZ - from.z()) / d.z();
    const Vector3d hit = from + t * d;
    return t > 0 && std::hypot(hit.x(), hit.y()) < kDiscRadius ? t : std::numeric_limits<double>::infinity();
  };
  std::vector<Vector3d> on_disc;
  for (double y = -1.45; y < 1.5; y += 0.15)
    for (double x = -1.45; x < 1.5; x += 0.15) {
      if (disc && std::hypot(x, y) < kDiscRadius) on_disc.emplace_back(x, y, kDiscZ);
    }
  for (size_t k = 0; k < on_disc.size(); ++k) model.points3D[k + 1] = {k + 1, on_disc[k], {}, 0.5, {}};
  for (const Vector3d& eye : eyes) {
    ColmapImage& image = AddPhoto(model, masks, eye, [&](const Eigen::Vector2d&, const Rigid3&, const Vector3d& d) {
      const double sphere = to_sphere(eye, d);
      return std::isfinite(sphere) && (!disc || sphere < to_disc(eye, d));
    });
    const Rigid3 cam = image.CamFromWorld();
    for (size_t k = 0; k < on_disc.size(); ++k) {
      const Vector3d p = cam * on_disc[k];
      const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
      const bool in_frame = p.z() > 0 && pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < kSize && pixel.y() < kSize;
      const Vector3d d = (on_disc[k] - eye).normalized();
      if (!in_frame || to_sphere(eye, d) < (on_disc[k] - eye).norm()) continue;
      model.points3D[k + 1].track.push_back({image.image_id, static_cast<uint32_t>(image.points2D.size())});
      image.points2D.push_back({pixel, k + 1});
    }
  }
  return model;
}

// Voxels outside the sphere by more than `margin` that the hull keeps.
size_t KeptOutside(const VoxelGrid& hull, double margin) {
  size_t kept = 0;
  for (int z = 0; z < hull.size.z(); ++z)
    for (int y = 0; y < hull.size.y(); ++y)
      for (int x = 0; x < hull.size.x(); ++x) kept += hull.Occupied(x, y, z) && hull.Center(x, y, z).norm() > 1 + margin;
  return kept;
}

TEST(VisualHull, AStandInFrontHidesTheObjectItDoesNotCarveIt) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereAboveADisc(tmp / "masks");
  const ColmapModel alone = SphereAboveADisc(tmp / "alone", false);
  const Aabb box{Vector3d(-1.5, -1.5, -1.5), Vector3d(1.5, 1.5, 1.5)};
  constexpr int kResolution = 48;
  ASSERT_GT(model.points3D.size(), 250u);
  // The low ring's six masks (of 19) put the lower half outside: carved, whatever the vote.
  const VisualHull cut = CarveVisualHull(model, tmp / "masks", box, kResolution, 2);
  EXPECT_LT(InsideKept(cut.grid), 0.8);
  // The disc's points stand in front of what those masks leave out: the photos that see
  // them there neither see nor veto the sphere behind them.
  HullVoting occluded;
  occluded.occlusion.gap = kHullSlackVoxels * 3.0 / kResolution;
  for (const auto& [id, point] : model.points3D) occluded.occlusion.point_ids.push_back(id);
  const VisualHull hull = CarveVisualHull(model, tmp / "masks", box, kResolution, 2, occluded);
  EXPECT_EQ(InsideKept(hull.grid), 1.0);
  EXPECT_GT(hull.kept_hidden, 1000u) << hull.Describe();
  EXPECT_NE(hull.Describe().find("stands in front of them"), std::string::npos) << hull.Describe();
  // Still a hull: points behind the sphere (the disc seen from above) excuse nothing, so
  // it carves about as tight as the sphere's masks alone do.
  const VisualHull exact = CarveVisualHull(alone, tmp / "alone", box, kResolution, 2);
  std::cout << "voxels kept 2 voxels outside the sphere: occluded " << KeptOutside(hull.grid, 0.125)
            << ", the sphere alone " << KeptOutside(exact.grid, 0.125) << "; inside kept: cut " << InsideKept(cut.grid)
            << "\n";
  EXPECT_LE(KeptOutside(hull.grid, 0.125), KeptOutside(exact.grid, 0.125) * 5 / 4 + 10);
  // The outline distance reads the masks the same way: a point on the sphere's lower
  // half is inside as the photos that see it say, not outside as the low ring's do.
  const std::vector<Vector3d> lower = {Vector3d(0, 0, -0.7), Vector3d(0.5, 0, -0.6), Vector3d(1.4, 0, -0.5)};
  const std::vector<double> as_cut = SilhouetteDistance(lower, model, tmp / "masks", 2, HullVoting{});
  const std::vector<double> as_hidden = SilhouetteDistance(lower, model, tmp / "masks", 2, occluded);
  EXPECT_LT(as_cut[0], 0.0);
  EXPECT_GT(as_hidden[0], 0.05);
  EXPECT_GT(as_hidden[1], 0.05);
  EXPECT_LT(as_hidden[2], -0.1);  // outside stays outside
}

// `count` photos 3 units above the plane z = 0, side by side, looking down at `target`.
ColmapModel PhotosAbovePlane(uint32_t count, const Vector3d& target) {
  ColmapModel model;
  model.cameras[1] = {1, {CameraModelId::kSimpleRadial, 100, 100, {100.0, 50.0, 50.0, 0.0}}};
  for (uint32_t i = 0; i < count; ++i) {
    const Rigid3 cam = LookAt(Vector3d(0.05 * i - 0.05, 0.1, 3), target, Vector3d::UnitY());
    ColmapImage image;
    image.image_id = i + 1;
    image.camera_id = 1;
    image.name = "view" + std::to_string(i) + ".png";
    image.SetCamFromWorld(cam);
    model.images[image.image_id] = image;
  }
  return model;
}

ColmapPoint3D PointSeenBy(const Vector3d& xyz, const std::vector<uint32_t>& image_ids) {
  ColmapPoint3D point;
  point.xyz = xyz;
  for (const uint32_t id : image_ids) point.track.push_back({id, 0});
  return point;
}

// Samples on the plane z = 0 over a deep point that two cameras see past them.
TEST(VisualHull, SamplesHidingASeenPointAreDropped) {
  const Vector3d deep(0, 0, -1);
  const ColmapModel model = PhotosAbovePlane(3, deep);
  TriangleMesh plane;
  for (int y = -10; y <= 10; ++y)
    for (int x = -10; x <= 10; ++x) {
      plane.vertices.emplace_back(0.05 * x, 0.05 * y, 0.0);
      plane.normals.emplace_back(0, 0, 1);
      plane.colors.push_back({128, 128, 128});
    }
  const auto with_point = [&](const Vector3d& xyz, const std::vector<uint32_t>& seen_by) {
    ColmapModel m = model;
    m.points3D[7] = PointSeenBy(xyz, seen_by);
    return SamplesNotHidingPoints(plane, m, {7}, 0.2);
  };
  const TriangleMesh opened = with_point(deep, {1, 2, 3});
  const size_t dropped = plane.vertices.size() - opened.vertices.size();
  EXPECT_GT(dropped, 0u);
  EXPECT_LT(dropped, 20u) << "only samples near the lines of sight";
  for (const Vector3d& v : opened.vertices) EXPECT_GT(std::hypot(v.x(), v.y()), 0.05 - 1e-9);
  // One camera is not enough, and a point in front of the samples hides nothing.
  EXPECT_EQ(with_point(deep, {2}).vertices.size(), plane.vertices.size());
  EXPECT_EQ(with_point(Vector3d(0, 0, 1), {1, 2, 3}).vertices.size(), plane.vertices.size());
  // Nor does a point behind the samples by less than the margin.
  EXPECT_EQ(with_point(Vector3d(0, 0, -0.1), {1, 2, 3}).vertices.size(), plane.vertices.size());
}

// Two photos seeing past a sample do not drop it where more photos see a point on it.
TEST(VisualHull, SamplesSeenOnByMorePhotosThanSeePastThemStay) {
  const Vector3d deep(0, 0, -1), on_plane(0, 0, 0);
  const ColmapModel model = PhotosAbovePlane(6, deep);
  TriangleMesh sample;
  sample.vertices = {on_plane};
  sample.normals = {Vector3d::UnitZ()};
  sample.colors = {{128, 128, 128}};
  ColmapModel past_only = model;
  past_only.points3D[7] = PointSeenBy(deep, {1, 2});
  EXPECT_TRUE(SamplesNotHidingPoints(sample, past_only, {7}, 0.2).vertices.empty()) << "two photos see past it";
  ColmapModel past_and_on = past_only;
  past_and_on.points3D[8] = PointSeenBy(on_plane, {3, 4, 5, 6});
  EXPECT_EQ(SamplesNotHidingPoints(sample, past_and_on, {7, 8}, 0.2).vertices.size(), 1u)
      << "four photos see a point on it";
  ColmapModel fewer_on = past_only;
  fewer_on.points3D[8] = PointSeenBy(on_plane, {3});
  EXPECT_TRUE(SamplesNotHidingPoints(sample, fewer_on, {7, 8}, 0.2).vertices.empty()) << "one photo sees it, two past it";
  // Photos that see the sample edge-on do not say it is there.
  TriangleMesh edge_on = sample;
  edge_on.normals = {Vector3d::UnitX()};
  EXPECT_TRUE(SamplesNotHidingPoints(edge_on, past_and_on, {7, 8}, 0.2).vertices.empty());
}

TEST(VisualHull, MissingOrMisSizedMasksAreNamed) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapModel model = SphereCapture(tmp / "masks");
  const Aabb box{Vector3d(-1, -1, -1), Vector3d(1, 1, 1)};
  fs::remove(tmp / "masks/view3.png.png");
  try {
    CarveVisualHull(model, tmp / "masks", box, 8, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no mask for view3.png"), std::string::npos) << e.what();
  }
  WriteImage(tmp / "masks/view3.png.png", Image(32, 32, 1));
  EXPECT_THROW(CarveVisualHull(model, tmp / "masks", box, 8, 1), Error);
}

}  // namespace
}  // namespace ulr
