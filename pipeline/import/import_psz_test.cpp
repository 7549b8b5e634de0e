// ulr import-psz against projects written here from a synthetic scene (both calibration
// dialects, flat .psz and cameras.xml), the real samples in ../shared/data when present,
// and every bad input.
#include "pipeline/import/import_psz.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <sstream>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_model.h"
#include "io/core/error.h"
#include "io/image/image.h"
#include "pipeline/eval/eval.h"
#include "pipeline/eval/pose_comparison.h"
#include "pipeline/progress.h"
#include "pipeline/synth/synth.h"
#include "tests/bundle_checks.h"
#include "tests/have_colmap.h"
#include "tests/lens_scene.h"
#include "tests/temp_dir.h"
#include "tests/zip_writer.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using testkit::TempDir;
using testkit::WriteZip;

enum class Dialect { kCurrent, kLegacy };

// The scene's ground-truth cameras (OPENCV lens) as Agisoft writes them. Two extra
// cameras: one disabled, one not aligned (no transform).
// With `components`, odd cameras belong to a component whose transform to world is a
// scaled turn (their poses written in its internal frame), even ones to an identity one.
std::string ChunkXml(const ColmapModel& model, Dialect dialect, const std::string& photo_prefix, bool frames,
                     const std::string& sensor_type = "frame", bool components = false) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 0, 1)).toRotationMatrix();
  const double scale = 2.0;
  const Eigen::Vector3d shift(5, -2, 1);
  const CameraIntrinsics& c = model.cameras.begin()->second.intrinsics;
  const std::vector<double>& p = c.params;  // fx fy cx cy k1 k2 p1 p2
  std::ostringstream x;
  x << std::setprecision(17);
  x << "<chunk id=\"3\" label=\"scan\" enabled=\"true\"><sensors><sensor id=\"0\" label=\"s\" type=\"" << sensor_type
    << "\"><resolution width=\"" << c.width << "\" height=\"" << c.height << "\"/>"
    << "<calibration type=\"frame\" class=\"initial\"><resolution width=\"" << c.width << "\" height=\"" << c.height
    << "\"/><f>1</f></calibration><calibration type=\"frame\" class=\"adjusted\"><resolution width=\"" << c.width
    << "\" height=\"" << c.height << "\"/>";
  if (dialect == Dialect::kCurrent) {
    x << "<f>" << p[1] << "</f><cx>" << p[2] - 0.5 * c.width << "</cx><cy>" << p[3] - 0.5 * c.height << "</cy><b1>"
      << p[0] - p[1] << "</b1><k1>" << p[4] << "</k1><k2>" << p[5] << "</k2><p1>" << p[7] << "</p1><p2>" << p[6]
      << "</p2>";
  } else {
    x << "<fx>" << p[0] << "</fx><fy>" << p[1] << "</fy><cx>" << p[2] << "</cx><cy>" << p[3] << "</cy><k1>" << p[4]
      << "</k1><k2>" << p[5] << "</k2><p1>" << p[6] << "</p1><p2>" << p[7] << "</p2>";
  }
  x << "</calibration></sensor></sensors>";
  if (components) {
    x << "<components><component id=\"0\"><transform><rotation>1 0 0 0 1 0 0 0 1</rotation><translation>0 0 0"
         "</translation><scale>1</scale></transform></component><component id=\"1\"><transform><rotation>";
    for (int i = 0; i < 9; ++i) x << turn(i / 3, i % 3) << " ";
    x << "</rotation><translation>" << shift.x() << " " << shift.y() << " " << shift.z() << "</translation><scale>"
      << scale << "</scale></transform></component></components>";
  }
  x << "<cameras>";
  for (const auto& [id, image] : model.images) {
    const Rigid3 cam = image.CamFromWorld();
    Eigen::Matrix3d r = cam.rotation.transpose();
    Eigen::Vector3d t = -(r * cam.translation);
    const bool turned = components && id % 2 == 1;
    if (turned) {  // world = scale * turn * internal + shift
      r = turn.transpose() * r;
      t = turn.transpose() * (t - shift) / scale;
    }
    x << "<camera id=\"" << id << "\" label=\"" << image.name << "\" sensor_id=\"0\""
      << (components ? (turned ? " component_id=\"1\"" : " component_id=\"0\"") : "") << "><transform>";
    for (int i = 0; i < 3; ++i) x << r(i, 0) << " " << r(i, 1) << " " << r(i, 2) << " " << t(i) << " ";
    x << "0 0 0 1</transform></camera>";
  }
  x << "<camera id=\"900\" label=\"off.jpg\" sensor_id=\"0\" enabled=\"false\"><transform>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 "
       "1</transform></camera><camera id=\"901\" label=\"lost.jpg\" sensor_id=\"0\"/></cameras>";
  if (frames) {
    x << "<frames><frame id=\"0\"><cameras>";
    for (const auto& [id, image] : model.images) {
      x << "<camera camera_id=\"" << id << "\"><photo path=\"" << photo_prefix << image.name << "\"/></camera>";
    }
    x << "</cameras></frame></frames>";
  }
  x << "</chunk>";
  return x.str();
}

std::string FlatDocument(const std::string& chunk) {
  return "<?xml version=\"1.0\"?><document version=\"1.2.0\"><chunks next_id=\"4\" active_id=\"3\">" + chunk +
         "</chunks></document>";
}

class ImportPszTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new fs::path(testkit::LensScene());
    model_ = new ColmapModel(ReadColmapModel(*scene_ / "colmap_gt"));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete scene_;
  }
  static const fs::path& Scene() { return *scene_; }

  // Imports, then checks cameras against the ground-truth bundle and renders its test views.
  static void ExpectGroundTruth(const fs::path& bundle_dir) {
    const Bundle imported = ReadBundle(bundle_dir);
    const Bundle truth = ReadBundle(Scene() / "bundle");
    testkit::ExpectSameCameras(imported, truth, 1e-9, 1e-9);
    testkit::ExpectHeldOutViewsLikeTheTruth(bundle_dir, Scene(), 0.5);
  }
  static fs::path* scene_;
  static ColmapModel* model_;
};
fs::path* ImportPszTest::scene_ = nullptr;
ColmapModel* ImportPszTest::model_ = nullptr;

TEST_F(ImportPszTest, FlatPszInBothDialectsEqualsTheGroundTruth) {
  for (const Dialect dialect : {Dialect::kCurrent, Dialect::kLegacy}) {
    TempDir out;
    fs::create_directories(out / "project");
    // Photo paths relative to the .psz's folder, as PhotoScan stores them.
    const std::string prefix = fs::relative(Scene() / "photos", out / "project").generic_string() + "/";
    WriteZip(out / "project/scan.psz", {{"doc.xml", FlatDocument(ChunkXml(*model_, dialect, prefix, true))}});
    ImportPszOptions o;
    o.project = out / "project/scan.psz";
    o.output = out / "bundle";
    o.mesh = Scene() / "mesh_gt.ply";
    const ImportPszSummary s = RunImportPsz(o);
    EXPECT_EQ(s.cameras, static_cast<int>(model_->images.size()) + 2);
    EXPECT_EQ(s.disabled, 1);
    EXPECT_EQ(s.not_aligned, 1);
    EXPECT_EQ(s.imported, static_cast<int>(model_->images.size()));
    ExpectGroundTruth(out / "bundle");
  }
}

// Metashape's nested layout: project.zip -> 0/chunk.zip -> 0/0/frame.zip, photo paths
// relative to the frame.zip's folder; as a .psx with NAME.files/ and as a .psz holding
// the same tree.
TEST_F(ImportPszTest, NestedLayoutsEqualTheGroundTruth) {
  TempDir out;
  std::string chunk = ChunkXml(*model_, Dialect::kCurrent, "", false);
  chunk.insert(chunk.rfind("</chunk>"), "<frames next_id=\"1\"><frame id=\"0\" path=\"0/frame.zip\"/></frames>");
  chunk = "<?xml version=\"1.0\"?>" + chunk;
  const std::string project = "<?xml version=\"1.0\"?><document version=\"1.2.0\"><chunks next_id=\"4\" "
                              "active_id=\"3\"><chunk id=\"3\" path=\"3/chunk.zip\"/></chunks></document>";
  const auto frame = [&](const fs::path& frame_folder) {
    const std::string prefix = fs::relative(Scene() / "photos", frame_folder).generic_string() + "/";
    std::string xml = "<?xml version=\"1.0\"?><frame version=\"1.2.0\"><cameras>";
    for (const auto& [id, image] : model_->images) {
      xml += "<camera camera_id=\"" + std::to_string(id) + "\"><photo path=\"" + prefix + image.name + "\"/></camera>";
    }
    return xml + "</cameras></frame>";
  };
  // .psx + scan.files/
  const fs::path files = out / "psx/scan.files";
  fs::create_directories(files / "3/0");
  std::ofstream(out / "psx/scan.psx") << "<?xml version=\"1.0\"?><document version=\"1.2.0\" "
                                         "path=\"{projectname}.files/project.zip\"/>";
  WriteZip(files / "project.zip", {{"doc.xml", project}});
  WriteZip(files / "3/chunk.zip", {{"doc.xml", chunk}});
  WriteZip(files / "3/0/frame.zip", {{"doc.xml", frame(files / "3/0")}});
  ImportPszOptions o;
  o.project = out / "psx/scan.psx";
  o.output = out / "bundle_psx";
  o.mesh = Scene() / "mesh_gt.ply";
  EXPECT_EQ(RunImportPsz(o).layout, "psx (nested archives)");
  ExpectGroundTruth(out / "bundle_psx");

  // The same tree inside one .psz: inner archives are members, photos beside the .psz.
  fs::create_directories(out / "psz");
  auto read = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const fs::path frame_zip = out / "frame.zip";
  WriteZip(frame_zip, {{"doc.xml", frame(out / "psz/3/0")}});
  WriteZip(out / "psz/scan.psz", {{"doc.xml", project},
                                  {"3/chunk.zip", read(files / "3/chunk.zip")},
                                  {"3/0/frame.zip", read(frame_zip)}});
  o.project = out / "psz/scan.psz";
  o.output = out / "bundle_psz";
  EXPECT_EQ(RunImportPsz(o).layout, "psz (nested archives)");
  ExpectGroundTruth(out / "bundle_psz");
}

TEST_F(ImportPszTest, ComponentsWithDifferentTransformsMeetInWorldCoordinates) {
  TempDir out;
  const std::string prefix = fs::relative(Scene() / "photos", out.path()).generic_string() + "/";
  WriteZip(out / "scan.psz", {{"doc.xml", FlatDocument(ChunkXml(*model_, Dialect::kLegacy, prefix, true, "frame", true))}});
  ImportPszOptions o;
  o.project = out / "scan.psz";
  o.output = out / "bundle";
  o.mesh = Scene() / "mesh_gt.ply";  // the ground truth's world
  RunImportPsz(o);
  ExpectGroundTruth(out / "bundle");
}

// Photos shrunk to half since the alignment: the calibration scales with them; a crop
// (another aspect) is refused.
TEST_F(ImportPszTest, ResizedPhotosScaleTheCalibration) {
  TempDir out;
  fs::create_directories(out / "half");
  for (const auto& [id, image] : model_->images) {
    const Image photo = ReadImage(Scene() / "photos" / image.name);
    WriteImage(out / "half" / image.name, ResizeImage(photo, photo.width / 2, photo.height / 2));
  }
  WriteZip(out / "scan.psz", {{"doc.xml", FlatDocument(ChunkXml(*model_, Dialect::kCurrent, "", true))}});
  ImportPszOptions o;
  o.project = out / "scan.psz";
  o.output = out / "bundle";
  o.photos = out / "half";
  o.mesh = Scene() / "mesh_gt.ply";
  RunImportPsz(o);
  const Bundle imported = ReadBundle(out / "bundle");
  const Bundle truth = ReadBundle(Scene() / "bundle");
  ASSERT_EQ(imported.views.size(), truth.views.size());
  for (size_t i = 0; i < truth.views.size(); ++i) {
    EXPECT_EQ(imported.views[i].camera.width * 2, truth.views[i].camera.width);
    EXPECT_NEAR(imported.views[i].camera.fx * 2, truth.views[i].camera.fx, 1e-9);
    EXPECT_NEAR(imported.views[i].camera.cy * 2, truth.views[i].camera.cy, 1e-9);
  }
  const auto& first = model_->images.begin()->second;
  const Image photo = ReadImage(Scene() / "photos" / first.name);
  WriteImage(out / "half" / first.name, ResizeImage(photo, photo.width / 2, photo.height / 3));
  o.output = out / "bundle2";
  try {
    RunImportPsz(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("another aspect"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "bundle2"));
}

TEST_F(ImportPszTest, CamerasXmlWithPhotosFolder) {
  TempDir out;
  std::ofstream(out / "cameras.xml") << "<?xml version=\"1.0\"?><document version=\"1.5.0\">"
                                     << ChunkXml(*model_, Dialect::kCurrent, "", false) << "</document>";
  ImportPszOptions o;
  o.project = out / "cameras.xml";
  o.output = out / "bundle";
  o.photos = Scene() / "photos";
  o.mesh = Scene() / "mesh_gt.ply";
  EXPECT_EQ(RunImportPsz(o).layout, "cameras.xml");
  ExpectGroundTruth(out / "bundle");
}

std::string ErrorOf(const ImportPszOptions& o) {
  try {
    RunImportPsz(o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(ImportPszTest, BadInputIsAClearErrorAndWritesNothing) {
  TempDir out;
  ImportPszOptions o;
  o.output = out / "bundle";
  o.mesh = Scene() / "mesh_gt.ply";
  const auto expect = [&](const fs::path& project, const std::string& words) {
    o.project = project;
    const std::string e = ErrorOf(o);
    EXPECT_NE(e.find(words), std::string::npos) << "wanted '" << words << "' in: " << e;
    EXPECT_FALSE(fs::exists(out / "bundle"));
  };
  std::ofstream(out / "text.psz") << "just text";
  expect(out / "text.psz", "not a readable zip archive");
  WriteZip(out / "nodoc.psz", {{"other.txt", "x"}});
  expect(out / "nodoc.psz", "holds no doc.xml");
  WriteZip(out / "broken.psz", {{"doc.xml", "<document><chunks><chunk>"}});
  expect(out / "broken.psz", "malformed XML");
  WriteZip(out / "fisheye.psz", {{"doc.xml", FlatDocument(ChunkXml(*model_, Dialect::kCurrent, "", true, "fisheye"))}});
  expect(out / "fisheye.psz", "type 'fisheye': not supported");
  // A nested project whose chunk path climbs out of the archive.
  WriteZip(out / "escape.psz", {{"doc.xml", "<document version=\"1.2.0\"><chunks active_id=\"0\"><chunk id=\"0\" "
                                            "path=\"../../etc/chunk.zip\"/></chunks></document>"}});
  expect(out / "escape.psz", "refusing member '../../etc/chunk.zip'");
  expect(out / "nothing.psz", "no such project file");
  std::ofstream(out / "project.txt") << "x";
  expect(out / "project.txt", "not an Agisoft project");

  // Missing photos: listed; with --allow-missing-photos the rest is imported.
  WriteZip(out / "lost.psz", {{"doc.xml", FlatDocument(ChunkXml(*model_, Dialect::kCurrent, "/nowhere/", true))}});
  expect(out / "lost.psz", "aligned cameras have no photo");
  fs::create_directories(out / "some");
  int copied = 0;
  for (const auto& [id, image] : model_->images) {
    if (copied++ < 3) fs::copy_file(Scene() / "photos" / image.name, out / "some" / image.name);
  }
  o.project = out / "lost.psz";
  o.photos = out / "some";
  EXPECT_NE(ErrorOf(o).find("--allow-missing-photos"), std::string::npos);
  o.allow_missing_photos = true;
  const ImportPszSummary s = RunImportPsz(o);
  EXPECT_EQ(s.imported, 3);
  EXPECT_EQ(s.missing_photos.size(), model_->images.size() - 3);
}

const fs::path kAgisoft = fs::path(ULR_SOURCE_DIR) / "../shared/data/agisoft";

TEST(ImportPszRealData, C4040zPhotosByFileNameAndTiePointProxy) {
  const fs::path psz = kAgisoft / "dbat-c4040z/c4040z.psz";
  if (!fs::exists(psz)) GTEST_SKIP() << "no " << psz << " (optional test data)";
  if (!testkit::HaveColmap()) GTEST_SKIP() << "colmap is not installed";
  Progress::SetQuiet(true);
  TempDir out;
  ImportPszOptions o;
  o.project = psz;
  o.output = out / "bundle";
  o.photos = kAgisoft / "dbat-c4040z/images";  // the stored paths are another machine's
  o.max_size = 320;
  o.holdout_every = 5;
  const ImportPszSummary s = RunImportPsz(o);
  std::cout << "c4040z: " << s.imported << " cameras, proxy " << s.proxy_route << "\n";
  EXPECT_EQ(s.imported, 21);
  EXPECT_NE(s.proxy_route.find("tie points"), std::string::npos);
  // The held-out photos, rendered from the others through the tie-point proxy.
  EvalOptions eval;
  eval.bundle = out / "bundle";
  eval.load.texture_size = 320;
  const EvalReport report = RunEval(eval);
  std::cout << "c4040z held-out photos: " << report.mean_psnr_db << " dB\n";
  EXPECT_EQ(report.views.size(), 4u);
  EXPECT_GT(report.mean_psnr_db, 15.0);
}

TEST(ImportPszRealData, MetashapeNestedProjectsParse) {
  const fs::path goya = kAgisoft / "metashape-goya_test/goya_test.psx";
  const fs::path wheat = kAgisoft / "metashape-wheat_tanashi/wheat_tanashi.psx";
  if (!fs::exists(goya) || !fs::exists(wheat)) GTEST_SKIP() << "no Metashape samples in " << kAgisoft;
  const AgisoftProject g = LoadAgisoftProject(goya, -1);
  EXPECT_EQ(g.layout, "psx (nested archives)");
  EXPECT_EQ(g.chunk.cameras.size(), 259u);
  const AgisoftProject w = LoadAgisoftProject(wheat, -1);
  EXPECT_EQ(w.chunk.cameras.size(), 138u);
  ASSERT_TRUE(w.chunk.world_from_chunk.has_value());
  const Similarity3& s = *w.chunk.world_from_chunk;
  EXPECT_GT(s.translation.norm(), 1e6);  // ECEF
  // Chunk -> world (ECEF) -> chunk in double, and the bundle's re-centring (float storage
  // of local = world - origin) lose less than a millimetre.
  double worst = 0;
  for (const AgisoftCamera& c : w.chunk.cameras) {
    if (!c.chunk_from_camera) continue;
    const Eigen::Vector3d chunk = c.chunk_from_camera->translation;
    const Eigen::Vector3d world = s.scale * (s.rotation * chunk) + s.translation;
    const Eigen::Vector3d back = s.rotation.transpose() * (world - s.translation) / s.scale;
    worst = std::max(worst, (back - chunk).norm() * s.scale);
    const Eigen::Vector3d origin = s.translation;
    const Eigen::Vector3f local = (world - origin).cast<float>();
    worst = std::max(worst, (local.cast<double>() + origin - world).norm());
  }
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
}  // namespace ulr
