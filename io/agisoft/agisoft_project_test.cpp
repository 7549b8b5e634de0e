#include "io/agisoft/agisoft_project.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "io/core/error.h"
#include "io/core/zip_archive.h"
#include "tests/temp_dir.h"
#include "tests/zip_writer.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

AgisoftCalibration RichLens() {
  AgisoftCalibration c;
  c.width = 1200;
  c.height = 800;
  c.f = 1000;
  c.cx = 12.5;
  c.cy = -7.25;
  c.b1 = 3.0;
  c.b2 = -1.5;
  c.k1 = -0.12;
  c.k2 = 0.05;
  c.k3 = -0.01;
  c.k4 = 0.002;
  c.p1 = 4e-4;
  c.p2 = -2e-4;
  c.p3 = 0.1;
  c.p4 = -0.05;
  return c;
}

TEST(AgisoftCamera, PixelToRayInvertsRayToPixel) {
  const AgisoftCalibration c = RichLens();
  double worst = 0;
  for (int y = 0; y <= 800; y += 40) {
    for (int x = 0; x <= 1200; x += 40) {
      const Eigen::Vector2d pixel(x, y);
      const Eigen::Vector2d ray = AgisoftCameraFromImage(c, pixel);
      worst = std::max(worst, (AgisoftImageFromCamera(c, {ray.x(), ray.y(), 1.0}) - pixel).norm());
    }
  }
  EXPECT_LT(worst, 1e-8);
}

// The legacy formula as Agisoft Lens wrote it, independently of FromLegacy.
Eigen::Vector2d LegacyProject(const LegacyAgisoftCalibration& l, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z(), r2 = x * x + y * y;
  const double radial = 1 + l.k1 * r2 + l.k2 * r2 * r2 + l.k3 * r2 * r2 * r2 + l.k4 * r2 * r2 * r2 * r2;
  const double xd = x * radial + l.p2 * (r2 + 2 * x * x) + 2 * l.p1 * x * y;
  const double yd = y * radial + l.p1 * (r2 + 2 * y * y) + 2 * l.p2 * x * y;
  return {l.cx + xd * l.fx + yd * l.skew, l.cy + yd * l.fy};
}

TEST(AgisoftCamera, LegacyDialectMapsExactly) {
  const LegacyAgisoftCalibration l{2272, 1704, 2327.99, 2333.20, 1135.89, 845.35, 0.7, -0.2487, 0.2802, 0.01, 0.0,
                                   0.0022547, 0.00043};
  const AgisoftCalibration c = FromLegacy(l);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 1.0);
    EXPECT_LT((AgisoftImageFromCamera(c, p) - LegacyProject(l, p)).norm(), 1e-9);
  }
}

constexpr const char* kProject = R"(<?xml version="1.0" encoding="UTF-8"?>
<document version="1.2.0">
  <chunks next_id="2" active_id="1">
    <chunk id="1" label="Main" enabled="true">
      <sensors next_id="2">
        <sensor id="0" label="cam" type="frame">
          <resolution width="640" height="480"/>
          <calibration type="frame" class="initial"><resolution width="640" height="480"/><f>500</f></calibration>
          <calibration type="frame" class="adjusted">
            <resolution width="640" height="480"/>
            <f>512.5</f><cx>3.5</cx><cy>-2</cy><b1>1.5</b1><b2>0.25</b2><k1>-0.1</k1><p1>0.001</p1><p2>-0.002</p2>
          </calibration>
        </sensor>
        <sensor id="1" label="old" type="frame">
          <resolution width="100" height="80"/>
          <calibration type="frame" class="adjusted"><fx>90</fx><fy>88</fy><cx>51</cx><cy>39</cy><p1>0.01</p1><p2>0.02</p2></calibration>
        </sensor>
      </sensors>
      <components><component id="0"><transform><rotation>1 0 0 0 1 0 0 0 1</rotation><translation>10 20 30</translation><scale>2</scale></transform></component></components>
      <cameras next_id="3">
        <camera id="0" label="a.jpg" sensor_id="0" component_id="0" enabled="true">
          <transform>1 0 0 1 0 1 0 2 0 0 1 3 0 0 0 1</transform>
        </camera>
        <group id="0" label="g"><camera id="1" label="b.jpg" sensor_id="1" enabled="false"><transform>0 -1 0 0 1 0 0 0 0 0 1 0 0 0 0 1</transform></camera></group>
        <camera id="2" label="c.jpg" sensor_id="0"/>
      </cameras>
      <transform><rotation>0 -1 0 1 0 0 0 0 1</rotation><translation>-3.9e6 3.4e6 3.7e6</translation><scale>1.5</scale></transform>
      <frames next_id="1"><frame id="0"><cameras>
        <camera camera_id="0"><photo path="../images/a.jpg"/></camera>
        <camera camera_id="2"><photo path="c.jpg"/></camera>
      </cameras><point_cloud><points path="points0.ply"/><projections camera_id="0" path="projections0.ply"/></point_cloud></frame></frames>
    </chunk>
  </chunks>
</document>)";

TEST(AgisoftProject, ReadsBothDialectsCamerasGroupsAndTransforms) {
  const AgisoftDocument doc = ParseAgisoftDocument(kProject, "doc.xml");
  EXPECT_EQ(doc.active_chunk_id, 1);
  ASSERT_EQ(doc.chunks.size(), 1u);
  const AgisoftChunk& chunk = doc.chunks[0];
  ASSERT_EQ(chunk.sensors.size(), 2u);
  const AgisoftSensor& current = chunk.sensors[0];
  EXPECT_TRUE(current.adjusted);  // over the initial one listed first
  EXPECT_FALSE(current.legacy_dialect);
  EXPECT_DOUBLE_EQ(current.calibration.f, 512.5);
  EXPECT_DOUBLE_EQ(current.calibration.cx, 3.5);
  EXPECT_DOUBLE_EQ(current.calibration.b2, 0.25);
  EXPECT_DOUBLE_EQ(current.calibration.p2, -0.002);
  const AgisoftSensor& legacy = chunk.sensors[1];
  EXPECT_TRUE(legacy.legacy_dialect);
  EXPECT_DOUBLE_EQ(legacy.calibration.f, 88);
  EXPECT_DOUBLE_EQ(legacy.calibration.b1, 2);
  EXPECT_DOUBLE_EQ(legacy.calibration.cx, 1);   // 51 absolute - 100/2
  EXPECT_DOUBLE_EQ(legacy.calibration.p1, 0.02);  // swapped from OpenCV's order
  ASSERT_EQ(chunk.cameras.size(), 3u);           // the one in a <group> too
  EXPECT_EQ(chunk.cameras[1].label, "b.jpg");
  EXPECT_FALSE(chunk.cameras[1].enabled);
  EXPECT_FALSE(chunk.cameras[2].chunk_from_camera.has_value());  // not aligned
  EXPECT_EQ(chunk.cameras[0].photo_path, "../images/a.jpg");
  EXPECT_EQ(chunk.cameras[0].chunk_from_camera->translation, Eigen::Vector3d(1, 2, 3));
  // Component transform for camera 0, the chunk's for camera 1.
  EXPECT_DOUBLE_EQ(chunk.WorldFromChunkFor(chunk.cameras[0]).scale, 2.0);
  EXPECT_DOUBLE_EQ(chunk.WorldFromChunkFor(chunk.cameras[1]).scale, 1.5);
  EXPECT_DOUBLE_EQ(chunk.WorldFromChunkFor(chunk.cameras[1]).translation.x(), -3.9e6);
  EXPECT_EQ(chunk.frame.tie_points.points, "points0.ply");
  EXPECT_EQ(chunk.frame.tie_points.projections.at(0), "projections0.ply");
}

TEST(AgisoftProject, BadXmlIsNamed) {
  const auto message = [](const std::string& xml) {
    try {
      ParseAgisoftDocument(xml, "proj.psz:doc.xml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("<document><chunks>").find("proj.psz:doc.xml: malformed XML"), std::string::npos);
  EXPECT_NE(message("<other/>").find("no <document>"), std::string::npos);
  EXPECT_NE(message("<document><chunks/></document>").find("no chunks"), std::string::npos);
  EXPECT_NE(message("<document><chunk><sensors><sensor id=\"3\"><resolution width=\"4\" height=\"4\"/>"
                    "<calibration><k1>1</k1></calibration></sensor></sensors></chunk></document>")
                .find("neither <f> nor <fx>"), std::string::npos);
  EXPECT_NE(message("<document><chunk><cameras><camera id=\"7\"><transform>1 2 3</transform></camera></cameras>"
                    "</chunk></document>").find("camera 7's <transform> needs 16 numbers"), std::string::npos);
}

TEST(ZipArchive, ReadsMembersAndRefusesUnsafeOnes) {
  testkit::TempDir tmp;
  const std::string bytes = testkit::ZipBytes(tmp / "archive.zip", {{"doc.xml", kProject}, {"../evil.txt", "x"}, {"big.bin", std::string(5000, 'a')}});
  ZipArchive zip = ZipArchive::FromBytes(bytes, "p.psz");
  EXPECT_TRUE(zip.Has("doc.xml"));
  EXPECT_EQ(zip.Read("doc.xml"), kProject);
  EXPECT_EQ(ParseAgisoftDocument(zip.Read("doc.xml"), "p.psz").chunks.size(), 1u);
  try {
    zip.Read("../evil.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("refusing member '../evil.txt'"), std::string::npos);
  }
  EXPECT_THROW(zip.Read("/etc/passwd"), Error);
  try {
    zip.Read("big.bin", 1000);  // a zip bomb's guard
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit"), std::string::npos);
  }
  EXPECT_THROW(zip.Read("missing.xml"), Error);
  EXPECT_THROW(ZipArchive::FromBytes("not a zip at all", "x.psz"), Error);
  EXPECT_THROW(ZipArchive::Open(tmp / "nothing.psz"), Error);
  EXPECT_FALSE(IsSafeMemberName("a/../b"));
  EXPECT_FALSE(IsSafeMemberName("C:\\x"));
  EXPECT_TRUE(IsSafeMemberName("0/0/frame.zip"));
}

// A zip bomb with honest sizes: each member under its limit, but together (nested
// archives included) more than the archive may inflate.
TEST(ZipArchive, NestedArchivesShareOneInflateBudget) {
  testkit::TempDir tmp;
  const std::string inner = testkit::ZipBytes(tmp / "archive.zip", {{"b.bin", std::string(3000, 'b')}});
  const std::string bytes = testkit::ZipBytes(tmp / "archive.zip", {{"a.bin", std::string(3000, 'a')}, {"inner.zip", inner}});
  ZipArchive outer = ZipArchive::FromBytes(bytes, "p.psz");
  EXPECT_GE(ZipArchive::DefaultBudgetBytes(), uint64_t{256} << 20);
  EXPECT_EQ(outer.BudgetLeft(), ZipArchive::DefaultBudgetBytes());
  outer.LimitBudget(5000 + inner.size());
  EXPECT_EQ(outer.Read("a.bin").size(), 3000u);
  const ZipArchive nested = ZipArchive::FromBytes(outer.Read("inner.zip"), "p.psz:inner.zip", &outer);
  EXPECT_EQ(nested.BudgetLeft(), 2000u);
  try {
    nested.Read("b.bin");
    FAIL() << "the nested member inflated past the shared budget";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("p.psz:inner.zip: member 'b.bin' inflates to 3000 bytes, more than the 2000 left"),
              std::string::npos) << e.what();
  }
  // An archive opened on its own has a budget of its own.
  EXPECT_EQ(ZipArchive::FromBytes(inner, "other.zip").Read("b.bin").size(), 3000u);
}

// Tie points of a real PhotoScan project, reprojected with its cameras: the median
// error says whether the camera model, dialect and frames are read right.
std::vector<double> TiePointErrors(const fs::path& psz, bool swap_p = false) {
  const ZipArchive zip = ZipArchive::Open(psz);
  const AgisoftDocument doc = ParseAgisoftDocument(zip.Read("doc.xml"), psz.string());
  const AgisoftChunk& chunk = doc.chunks.at(0);
  std::map<int64_t, Eigen::Vector3d> points;
  for (const AgisoftTiePoint& p : ParseAgisoftPoints(zip.Read(chunk.frame.tie_points.points), chunk.frame.tie_points.points)) {
    points[p.id] = p.xyz;
  }
  std::vector<double> errors;
  for (const AgisoftCamera& camera : chunk.cameras) {
    if (!camera.chunk_from_camera || !chunk.frame.tie_points.projections.count(camera.id)) continue;
    AgisoftCalibration c = chunk.FindSensor(camera.sensor_id)->calibration;
    if (swap_p) std::swap(c.p1, c.p2);
    const std::string path = chunk.frame.tie_points.projections.at(camera.id);
    const Rigid3& pose = *camera.chunk_from_camera;
    for (const AgisoftProjection& p : ParseAgisoftProjections(zip.Read(path), path)) {
      const auto point = points.find(p.id);
      if (point == points.end()) continue;
      const Eigen::Vector3d x = pose.rotation.transpose() * (point->second - pose.translation);
      if (x.z() <= 0) continue;
      errors.push_back((AgisoftImageFromCamera(c, x) - p.xy).norm());
    }
  }
  std::sort(errors.begin(), errors.end());
  return errors;
}

const fs::path kAgisoftData = fs::path(ULR_SOURCE_DIR) / "../shared/data/agisoft";

TEST(AgisoftProject, DbatSxbTiePointsReproject) {
  const fs::path psz = kAgisoftData / "dbat-sxb/psprojects/sxb.psz";
  if (!fs::exists(psz)) GTEST_SKIP() << "no " << psz << " (optional test data)";
  const std::vector<double> e = TiePointErrors(psz);
  ASSERT_GT(e.size(), 1000u);
  std::cout << "sxb: " << e.size() << " observations, median " << e[e.size() / 2] << " px\n";
  EXPECT_LT(e[e.size() / 2], 1.0);
}

TEST(AgisoftProject, DbatC4040zTangentialOrder) {
  const fs::path psz = kAgisoftData / "dbat-c4040z/c4040z.psz";
  if (!fs::exists(psz)) GTEST_SKIP() << "no " << psz << " (optional test data)";
  const std::vector<double> right = TiePointErrors(psz), swapped = TiePointErrors(psz, true);
  ASSERT_GT(right.size(), 10000u);
  std::cout << "c4040z: " << right.size() << " observations, median " << right[right.size() / 2]
            << " px; with p1/p2 the other way round " << swapped[swapped.size() / 2] << " px\n";
  EXPECT_LT(right[right.size() / 2], 1.0);
  EXPECT_GT(swapped[swapped.size() / 2], 1.5 * right[right.size() / 2]);
}

}  // namespace
}  // namespace ulr
