#include "pipeline/reconstruct/photo_refinement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "io/core/error.h"
#include "io/image/image.h"
#include "pipeline/progress.h"
#include "tests/temp_dir.h"
#include "tests/uv_sphere.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

// A texture fixed on the unit sphere: sharp enough for patches a few pixels wide.
double Texture(const Vector3d& p) {
  return 0.5 + 0.2 * std::sin(23 * p.x() + 3 * std::sin(17 * p.y())) * std::cos(19 * p.z() + 2 * p.x()) +
         0.15 * std::sin(31 * p.y() - 11 * p.z());
}

// Twelve views of the textured unit sphere, ray-cast exactly, on two rings at 4 radii;
// with `mask_radius`, each view has the mask of a sphere that large (generous masks).
Bundle SphereBundle(const fs::path& dir, double proxy_radius, double mask_radius = 0) {
  Bundle bundle;
  bundle.scene = {Vector3d::Zero(), 1.0, Vector3d::UnitZ()};
  bundle.mesh = testkit::UvSphere(Vector3d::Zero(), proxy_radius, 48, 64);
  fs::create_directories(dir / "images");
  const PinholeCamera camera{160, 160, 180.0, 180.0, 80.0, 80.0};
  for (int i = 0; i < 12; ++i) {
    const double azimuth = i * std::numbers::pi / 6 + (i % 2) * 0.2, height = i % 2 ? 1.2 : -0.8;
    const Vector3d eye(4 * std::cos(azimuth), 4 * std::sin(azimuth), height);
    const Rigid3 cam_from_local = LookAt(eye, Vector3d::Zero(), Vector3d::UnitZ());
    Image image(camera.width, camera.height, 3, 0.0f), mask(camera.width, camera.height, 1, 0.0f);
    const Vector3d centre = CameraCenter(cam_from_local);
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) {
        const Vector3d d =
            (cam_from_local.rotation.transpose() * camera.Unproject(Eigen::Vector2d(x + 0.5, y + 0.5))).normalized();
        const double b = centre.dot(d);
        if (b * b - (centre.squaredNorm() - mask_radius * mask_radius) >= 0) mask.at(x, y, 0) = 1.0f;
        const double disc = b * b - (centre.squaredNorm() - 1.0);
        if (disc < 0) continue;
        const Vector3d hit = centre + (-b - std::sqrt(disc)) * d;
        const float value = static_cast<float>(Texture(hit));
        for (int k = 0; k < 3; ++k) image.at(x, y, k) = value;
      }
    const std::string name = StrCat("view", i);
    WriteImage(dir / "images" / (name + ".png"), image);
    fs::path mask_file;
    if (mask_radius > 0) {
      fs::create_directories(dir / "masks");
      mask_file = fs::path("masks") / (name + ".png");
      WriteImage(dir / mask_file, mask);
    }
    bundle.views.push_back({name, fs::path("images") / (name + ".png"), mask_file, camera, cam_from_local});
  }
  return bundle;
}

double MeanRadialError(const TriangleMesh& mesh) {
  double sum = 0;
  for (const Vector3d& v : mesh.vertices) sum += std::abs(v.norm() - 1.0);
  return sum / static_cast<double>(mesh.vertices.size());
}

TEST(PhotoRefinement, MovesAProxyTooLargeOntoTheSurfaceThePhotosShow) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  Bundle bundle = SphereBundle(tmp.path(), 1.02);
  RefinementOptions options;
  options.search_share = 0.04;  // the proxy is 2% out
  options.validation_every = 4;
  const double before = MeanRadialError(bundle.mesh);
  const RefinementReport report = RefineProxy(bundle, tmp.path(), options);
  const double after = MeanRadialError(bundle.mesh);
  std::cout << report.Describe() << "\nmean |r - 1|: " << before << " -> " << after << "\n";
  EXPECT_TRUE(report.ran);
  EXPECT_EQ(report.levels, 2);
  EXPECT_GT(report.with_data, bundle.mesh.vertices.size() / 3);
  EXPECT_LT(after, 0.5 * before) << "most of the 2% taken out";
  EXPECT_GT(report.validation_after, report.validation_before) << "the views left out agree better";
  EXPECT_GT(report.regions_kept, report.regions_reverted);
  for (const Vector3d& v : bundle.mesh.vertices) ASSERT_TRUE(v.allFinite());
}

// The proxy's outline in a view: per direction round the optical axis (36 sectors), the
// largest angle from the axis a vertex reaches, radians.
std::vector<double> OutlineAngles(const TriangleMesh& mesh, const BundleView& view) {
  std::vector<double> outline(36, 0.0);
  for (const Vector3d& v : mesh.vertices) {
    const Vector3d p = view.cam_from_local * v;
    const double polar = std::atan2(p.y(), p.x()) + std::numbers::pi;
    const size_t sector = std::min<size_t>(35, static_cast<size_t>(polar / (2 * std::numbers::pi) * 36));
    outline[sector] = std::max(outline[sector], std::atan2(std::hypot(p.x(), p.y()), p.z()));
  }
  return outline;
}

TEST(PhotoRefinement, NeverPullsTheProxyInsideItsMasks) {
  // Masks and proxy 3% larger than the object the photos show (as a visual hull from
  // generous masks stands): the photos pull the proxy in, but where its outline draws a
  // mask's, a move would leave the mask's rim uncovered, and is reverted.
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  Bundle bundle = SphereBundle(tmp.path(), 1.03, 1.03);
  std::vector<std::vector<double>> before;
  for (const BundleView& view : bundle.views) before.push_back(OutlineAngles(bundle.mesh, view));
  RefinementOptions options;
  options.search_share = 0.04;
  const RefinementReport report = RefineProxy(bundle, tmp.path(), options);
  std::cout << report.Describe() << "\n";
  EXPECT_GT(report.regions_uncovering, 0u);
  const double pixel = 1.0 / bundle.views[0].camera.fx;  // radians, near the axis
  for (size_t v = 0; v < bundle.views.size(); ++v) {
    const std::vector<double> after = OutlineAngles(bundle.mesh, bundle.views[v]);
    for (size_t k = 0; k < after.size(); ++k) {
      EXPECT_GT(after[k], before[v][k] - 0.3 * pixel) << bundle.views[v].name << ", sector " << k;
    }
  }
}

TEST(PhotoRefinement, AProxyOnTheSurfaceStaysThere) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  Bundle bundle = SphereBundle(tmp.path(), 1.0);
  const double before = MeanRadialError(bundle.mesh);  // the facets' own error
  RefinementOptions options;
  options.search_share = 0.04;
  RefineProxy(bundle, tmp.path(), options);
  EXPECT_LT(MeanRadialError(bundle.mesh), before + 0.004) << "nothing to gain: barely moved";
}

TEST(PhotoRefinement, OffOrBadOptionsDoNothingOrSayWhy) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  Bundle bundle = SphereBundle(tmp.path(), 1.02);
  const TriangleMesh original = bundle.mesh;
  RefinementOptions off;
  off.seconds = 0;
  EXPECT_FALSE(RefineProxy(bundle, tmp.path(), off).ran);
  EXPECT_EQ(bundle.mesh.vertices, original.vertices);
  RefinementOptions bad;
  bad.search_share = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RefineProxy(bundle, tmp.path(), bad), Error);
  fs::remove(tmp.path() / "images/view3.png");
  try {
    RefineProxy(bundle, tmp.path(), RefinementOptions{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("view3.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ulr
