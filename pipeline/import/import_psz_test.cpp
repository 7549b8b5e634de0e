// ulr import-psz against projects written here from a synthetic scene (both calibration
// dialects, flat .psz and cameras.xml), the real samples in ../shared/data when present,
// and every bad input.
#include "pipeline/import/import_psz.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_model.h"
#include "io/core/error.h"
#include "io/geometry/camera_model.h"
#include "io/geometry/surface_distance.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "io/ply/ply.h"
#include "pipeline/eval/eval.h"
#include "pipeline/eval/pose_comparison.h"
#include "pipeline/progress.h"
#include "pipeline/synth/synth.h"
#include "tests/bundle_checks.h"
#include "tests/have_colmap.h"
#include "tests/lens_scene.h"
#include "tests/temp_dir.h"
#include "tests/uv_sphere.h"
#include "tests/zip_writer.h"
#include "tests/text_files.h"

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
  // Every view of `imported` (in `dir`) has a mask differing from the truth's view's in
  // under `share` of the truth's object pixels.
  static void ExpectMasksLikeTheTruth(const Bundle& imported, const fs::path& dir, double share) {
    const Bundle truth = ReadBundle(Scene() / "bundle");
    ASSERT_EQ(imported.views.size(), truth.views.size());
    for (size_t i = 0; i < imported.views.size(); ++i) {
      ASSERT_FALSE(imported.views[i].mask.empty()) << imported.views[i].name;
      const Image a = ReadMask(dir / imported.views[i].mask);
      const Image b = ReadMask(Scene() / "bundle" / truth.views[i].mask);
      ASSERT_EQ(a.data.size(), b.data.size()) << imported.views[i].name;
      size_t differ = 0, object = 0;
      for (size_t k = 0; k < a.data.size(); ++k) {
        differ += (a.data[k] > 0.5f) != (b.data[k] > 0.5f);
        object += b.data[k] > 0.5f;
      }
      EXPECT_LT(static_cast<double>(differ), share * static_cast<double>(object)) << imported.views[i].name;
    }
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
    o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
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
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
  o.project = out / "psx/scan.psx";
  o.output = out / "bundle_psx";
  o.mesh = Scene() / "mesh_gt.ply";
  EXPECT_EQ(RunImportPsz(o).layout, "psx (nested archives)");
  ExpectGroundTruth(out / "bundle_psx");

  // The same tree inside one .psz: inner archives are members, photos beside the .psz.
  fs::create_directories(out / "psz");
  const auto read = [](const fs::path& f) { return testkit::ReadText(f); };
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
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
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
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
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
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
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
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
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
  try {
    ParseMaskEstimation("sometimes");
    ADD_FAILURE() << "'sometimes' parsed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--estimate-masks: 'sometimes' (choose auto, always or never)"),
              std::string::npos) << e.what();
  }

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

// ---------------------------------------------------------------------------------
// What a Metashape frame holds besides its photos: model.zip, point_cloud.zip, masks.zip.

// A binary little-endian PLY table of one vertex element, as Agisoft writes its tie
// points: `properties` as "type name", rows packed by `write_row`.
template <typename WriteRow>
std::string PlyTable(const std::vector<std::string>& properties, size_t rows, WriteRow write_row) {
  std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(rows) + "\n";
  for (const std::string& p : properties) out += "property " + p + "\n";
  out += "end_header\n";
  for (size_t r = 0; r < rows; ++r) write_row(r, out);
  return out;
}
template <typename T>
void Put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// Tie points as Agisoft would have them for the scene: points on the true surface, each
// observed (where the photo sees it: inside the frame, nothing of the object in front)
// at its exact projection through the scene's lens. `room`: that many more off the object, half on
// the turntable's floor round and under it, half on a wall beyond the cameras, each
// observed where nothing of the object stands between it and the camera: what masks
// must keep out of the proxy.
struct SceneTiePoints {
  std::vector<Eigen::Vector3d> points;
  std::map<uint32_t, std::vector<std::pair<Eigen::Vector2d, uint32_t>>> seen;  // image id -> (xy, track)
  size_t room_seen_by_3 = 0;  // of the room's points, those 3 or more cameras see
};
// The depth of the nearest surface of `mesh` along each ray of one camera, on a grid of
// its pinhole directions (twice the photo's resolution, half as wide again each side for
// the lens's reach): a z-buffer, for what the photo sees. Occlusion needs no lens: a
// point and what hides it lie on the same ray.
class DepthBuffer {
 public:
  DepthBuffer(const TriangleMesh& mesh, const Rigid3& cam_from_world, const CameraIntrinsics& lens)
      : cam_(cam_from_world),
        f_(2.0 * FocalX(lens)),
        cx_(2.0 * PrincipalX(lens) + lens.width),
        cy_(2.0 * PrincipalY(lens) + lens.height),
        width_(4 * lens.width),
        height_(4 * lens.height),
        depth_(static_cast<size_t>(width_ * height_), std::numeric_limits<double>::infinity()) {
    std::vector<Eigen::Vector3d> p(mesh.vertices.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = cam_ * mesh.vertices[i];
    for (const auto& f : mesh.faces) Rasterize(p[f[0]], p[f[1]], p[f[2]]);
  }
  // Whether the mesh hides `x` (world): something nearer on its ray by more than `gap`.
  bool Hides(const Eigen::Vector3d& x, double gap) const {
    const Eigen::Vector3d q = cam_ * x;
    const Eigen::Vector2d s = Screen(q);
    const int u = static_cast<int>(s.x()), v = static_cast<int>(s.y());
    if (!(q.z() > 0) || u < 0 || v < 0 || u >= width_ || v >= height_) return false;
    return depth_[static_cast<size_t>(v * width_ + u)] < q.z() - gap;
  }

 private:
  Eigen::Vector2d Screen(const Eigen::Vector3d& q) const { return {f_ * q.x() / q.z() + cx_, f_ * q.y() / q.z() + cy_}; }
  // Depth interpolated as 1/z is linear on the screen.
  void Rasterize(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    if (!(a.z() > 0 && b.z() > 0 && c.z() > 0)) return;
    const Eigen::Vector2d sa = Screen(a), sb = Screen(b), sc = Screen(c);
    const double area = (sb - sa).x() * (sc - sa).y() - (sb - sa).y() * (sc - sa).x();
    if (std::abs(area) < 1e-12) return;
    const int u0 = std::max(0, static_cast<int>(std::floor(std::min({sa.x(), sb.x(), sc.x()}))));
    const int u1 = std::min(width_ - 1, static_cast<int>(std::ceil(std::max({sa.x(), sb.x(), sc.x()}))));
    const int v0 = std::max(0, static_cast<int>(std::floor(std::min({sa.y(), sb.y(), sc.y()}))));
    const int v1 = std::min(height_ - 1, static_cast<int>(std::ceil(std::max({sa.y(), sb.y(), sc.y()}))));
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector2d s(u + 0.5, v + 0.5);
        const double wa = ((sb - s).x() * (sc - s).y() - (sb - s).y() * (sc - s).x()) / area;
        const double wb = ((sc - s).x() * (sa - s).y() - (sc - s).y() * (sa - s).x()) / area;
        const double wc = 1.0 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const double z = 1.0 / (wa / a.z() + wb / b.z() + wc / c.z());
        double& d = depth_[static_cast<size_t>(v * width_ + u)];
        d = std::min(d, z);
      }
  }
  Rigid3 cam_;
  double f_, cx_, cy_;
  int width_, height_;
  std::vector<double> depth_;
};
SceneTiePoints TiePointsOf(const fs::path& scene, const ColmapModel& model, size_t count, size_t room) {
  const TriangleMesh truth = ReadPly(scene / "mesh_gt.ply");
  const std::vector<Eigen::Vector3d> samples = SurfaceSamples(truth, count, 7);
  const Aabb box = BoundingBox(truth);
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  const Eigen::Vector3d extent = box.max - box.min;
  double camera_distance = 0.0;
  for (const auto& [id, image] : model.images) {
    camera_distance = std::max(camera_distance, (CameraCenter(image.CamFromWorld()) - centre).norm());
  }
  std::vector<Eigen::Vector3d> room_points;
  for (size_t k = 0; k < room; ++k) {
    const double a = 2.399963 * static_cast<double>(k);  // golden-angle steps
    if (k % 2 == 0) {  // the floor the object stands on, a disc twice its width
      const double r = 2.0 * std::sqrt((static_cast<double>(k / 2) + 0.5) / static_cast<double>((room + 1) / 2));
      room_points.emplace_back(centre.x() + r * extent.x() * std::cos(a), centre.y() + r * extent.y() * std::sin(a),
                               box.min.z());
    } else {  // the wall, at the object's heights
      const double h = box.min.z() + extent.z() * std::fmod(0.618034 * static_cast<double>(k), 1.0);
      room_points.emplace_back(centre.x() + 1.5 * camera_distance * std::cos(a),
                               centre.y() + 1.5 * camera_distance * std::sin(a), h);
    }
  }
  std::map<uint32_t, DepthBuffer> sees;  // what each photo sees of the object
  const CameraIntrinsics& lens = model.cameras.begin()->second.intrinsics;
  for (const auto& [id, image] : model.images) sees.emplace(id, DepthBuffer(truth, image.CamFromWorld(), lens));
  const double gap = 0.003 * extent.norm();  // the surface's own samples are not hidden by it
  SceneTiePoints t;
  for (size_t i = 0; i < samples.size() + room; ++i) {
    const bool in_room = i >= samples.size();
    const Eigen::Vector3d x = in_room ? room_points[i - samples.size()] : samples[i];
    const uint32_t track = static_cast<uint32_t>(t.points.size());
    int views = 0;
    for (const auto& [id, image] : model.images) {
      const Rigid3 cam = image.CamFromWorld();
      const Eigen::Vector3d xc = cam.rotation * x + cam.translation;
      if (!(xc.z() > 0)) continue;
      const Eigen::Vector2d xy = ImageFromCamera(lens, xc);
      if (xy.x() < 0 || xy.y() < 0 || xy.x() >= lens.width || xy.y() >= lens.height) continue;
      if (sees.at(id).Hides(x, gap)) continue;
      t.seen[id].push_back({xy, track});
      ++views;
    }
    if (in_room && views >= 3) ++t.room_seen_by_3;
    t.points.push_back(x);
  }
  return t;
}

// point_cloud.zip as Metashape 1.x writes it (doc.xml; points.ply, tracks.ply, pK.ply),
// or (`old_names`) without a doc.xml, in PhotoScan's names (points0.ply, tracks0.ply,
// projectionsK.ply).
testkit::ZipMembers PointCloudZip(const SceneTiePoints& t, bool old_names) {
  const std::string points_name = old_names ? "points0.ply" : "points.ply";
  const std::string tracks_name = old_names ? "tracks0.ply" : "tracks.ply";
  testkit::ZipMembers entries;
  entries.push_back({points_name, PlyTable({"float x", "float y", "float z", "uint id"}, t.points.size(),
                                           [&](size_t r, std::string& out) {
                                             for (int k = 0; k < 3; ++k) Put(out, static_cast<float>(t.points[r][k]));
                                             Put(out, static_cast<uint32_t>(r));
                                           })});
  entries.push_back({tracks_name, PlyTable({"uchar red", "uchar green", "uchar blue"}, t.points.size(),
                                           [](size_t, std::string& out) { out.append(3, '\x80'); })});
  std::string doc = "<?xml version=\"1.0\"?><point_cloud version=\"1.2.0\"><points path=\"" + points_name +
                    "\"/><tracks path=\"" + tracks_name + "\"/>";
  for (const auto& [id, observations] : t.seen) {
    const std::string name = (old_names ? "projections" : "p") + std::to_string(id) + ".ply";
    entries.push_back({name, PlyTable({"float x", "float y", "float size", "int id"}, observations.size(),
                                      [&](size_t r, std::string& out) {
                                        Put(out, static_cast<float>(observations[r].first.x()));
                                        Put(out, static_cast<float>(observations[r].first.y()));
                                        Put(out, 2.0f);
                                        Put(out, static_cast<int32_t>(observations[r].second));
                                      })});
    doc += "<projections camera_id=\"" + std::to_string(id) + "\" path=\"" + name + "\"/>";
  }
  if (!old_names) entries.push_back({"doc.xml", doc + "</point_cloud>"});
  return entries;
}

// masks.zip as Metashape writes it (doc.xml, one PNG per camera): the scene's true
// silhouettes of its photos.
testkit::ZipMembers MasksZip(const fs::path& scene, const ColmapModel& model) {
  testkit::ZipMembers masks;
  std::string doc = "<?xml version=\"1.0\"?><masks version=\"1.2.0\">";
  for (const auto& [id, image] : model.images) {
    const std::string name = StrCat("c", id, ".png");
    masks.push_back({name, testkit::ReadText(scene / "photo_masks" / fs::path(image.name).stem().concat(".png"))});
    doc += StrCat("<mask camera_id=\"", id, "\" path=\"", name, "\"/>");
  }
  masks.push_back({"doc.xml", doc + "</masks>"});
  return masks;
}

// A Metashape .psx (NAME.files/project.zip -> 3/chunk.zip -> 3/0/frame.zip) of the scene,
// its frame naming `products` (XML elements, paths relative to the frame's folder), with
// `archives` written at those paths (relative to NAME.files/3/0/). `models` goes into the
// chunk's doc.xml (e.g. <models active_id="1">...</models>).
fs::path WriteNestedProject(const fs::path& dir, const ColmapModel& model, const fs::path& scene,
                            const std::string& products,
                            const std::vector<std::pair<std::string, testkit::ZipMembers>>& archives,
                            const std::string& models = "") {
  std::string chunk = ChunkXml(model, Dialect::kCurrent, "", false);
  chunk.insert(chunk.rfind("</chunk>"), models + "<frames next_id=\"1\"><frame id=\"0\" path=\"0/frame.zip\"/></frames>");
  const fs::path files = dir / "scan.files";
  fs::create_directories(files / "3/0");
  std::ofstream(dir / "scan.psx") << "<?xml version=\"1.0\"?><document version=\"1.2.0\" "
                                     "path=\"{projectname}.files/project.zip\"/>";
  WriteZip(files / "project.zip", {{"doc.xml", "<?xml version=\"1.0\"?><document version=\"1.2.0\"><chunks "
                                               "next_id=\"4\" active_id=\"3\"><chunk id=\"3\" path=\"3/chunk.zip\"/>"
                                               "</chunks></document>"}});
  WriteZip(files / "3/chunk.zip", {{"doc.xml", "<?xml version=\"1.0\"?>" + chunk}});
  const std::string prefix = fs::relative(scene / "photos", files / "3/0").generic_string() + "/";
  std::string frame = "<?xml version=\"1.0\"?><frame version=\"1.2.0\"><cameras>";
  for (const auto& [id, image] : model.images) {
    frame += "<camera camera_id=\"" + std::to_string(id) + "\"><photo path=\"" + prefix + image.name + "\"/></camera>";
  }
  WriteZip(files / "3/0/frame.zip", {{"doc.xml", frame + "</cameras>" + products + "</frame>"}});
  for (const auto& [path, entries] : archives) {
    fs::create_directories((files / "3/0" / path).parent_path());
    WriteZip(files / "3/0" / path, entries);
  }
  return dir / "scan.psx";
}

// A nested project whose frame holds only point_cloud.zip with `tie`.
fs::path PointCloudProject(const fs::path& dir, const ColmapModel& model, const fs::path& scene, const SceneTiePoints& tie,
                           bool old_names = false) {
  return WriteNestedProject(dir, model, scene, "<point_cloud path=\"point_cloud/point_cloud.zip\"/>",
                            {{"point_cloud/point_cloud.zip", PointCloudZip(tie, old_names)}});
}

// Options to import `project` into `output` with poisson_mesher on one thread: beside
// CTest's other tests 18 s, not 35 s at 2 threads, with the 2 cores busy.
ImportPszOptions OneThreadImport(const fs::path& project, const fs::path& output) {
  ImportPszOptions o;
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
  o.project = project;
  o.output = output;
  o.threads = 1;
  return o;
}

// model.zip: <model><mesh path>, the mesh in chunk coordinates.
testkit::ZipMembers ModelZip(const TriangleMesh& mesh, const fs::path& scratch) {
  WritePly(scratch, mesh);
  return {{"doc.xml", "<?xml version=\"1.0\"?><model version=\"1.2.0\"><mesh path=\"mesh.ply\"/></model>"},
          {"mesh.ply", testkit::ReadText(scratch)}};
}

TEST_F(ImportPszTest, TheProjectsOwnModelIsTheProxyTheActiveOneAndSimplified) {
  TempDir out;
  const TriangleMesh truth = ReadPly(Scene() / "mesh_gt.ply");
  // Two models; the chunk marks model 1 active (model 0 is a ball that would fail the views).
  const Aabb box = BoundingBox(truth);
  const TriangleMesh ball = testkit::UvSphere(0.5 * (box.min + box.max), 0.3 * (box.max - box.min).norm(), 8, 16);
  const fs::path psx = WriteNestedProject(
      out / "p", *model_, Scene(),
      "<model id=\"0\" path=\"model/model.zip\"/><model id=\"1\" path=\"model.1/model.zip\"/>",
      {{"model/model.zip", ModelZip(ball, out / "ball.ply")}, {"model.1/model.zip", ModelZip(truth, out / "truth.ply")}},
      "<models next_id=\"2\" active_id=\"1\"><model id=\"0\"/><model id=\"1\"/></models>");
  ImportPszOptions o;
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
  o.project = psx;
  o.output = out / "bundle";
  const ImportPszSummary s = RunImportPsz(o);
  std::cout << "proxy: " << s.proxy_route << "\n";
  EXPECT_NE(s.proxy_route.find("model.1/model.zip:mesh.ply"), std::string::npos) << s.proxy_route;
  EXPECT_EQ(s.proxy_route.find("simplified"), std::string::npos) << s.proxy_route;
  EXPECT_EQ(ReadBundle(out / "bundle").mesh.faces.size(), truth.faces.size());
  ExpectGroundTruth(out / "bundle");
  EXPECT_FALSE(fs::exists(out / "bundle.workspace")) << "the default workspace goes at the end";

  // Simplified to a quarter of its faces: the error said, the views the same.
  o.max_faces = truth.faces.size() / 4;
  o.output = out / "quarter";
  const ImportPszSummary q = RunImportPsz(o);
  std::cout << "proxy: " << q.proxy_route << "\n";
  EXPECT_NE(q.proxy_route.find("simplified to"), std::string::npos) << q.proxy_route;
  EXPECT_LE(ReadBundle(out / "quarter").mesh.faces.size(), o.max_faces);
  ExpectGroundTruth(out / "quarter");

  // --mesh comes first, and the summary says what it passed over.
  o.mesh = Scene() / "mesh_gt.ply";
  o.output = out / "given";
  const ImportPszSummary g = RunImportPsz(o);
  ASSERT_EQ(g.proxy_passed_over.size(), 1u);
  EXPECT_NE(g.proxy_passed_over[0].find("--mesh comes first"), std::string::npos);
}

// Without masks the tie points are the proxy alone (reconstruct's route without masks):
// on this one-ring scene measured 0.81 dB below the truth's views (the model route:
// +0.04 dB; the project's masks, below: 0.42 dB; masks estimated, below: 0.60 dB).
TEST_F(ImportPszTest, TiePointsInPointCloudZipInBothStylesMakeTheProxy) {
  const SceneTiePoints tie = TiePointsOf(Scene(), *model_, 6000, 0);
  for (const bool old_names : {false, true}) {
    TempDir out;
    const ImportPszSummary s =
        RunImportPsz(OneThreadImport(PointCloudProject(out / "p", *model_, Scene(), tie, old_names), out / "bundle"));
    std::cout << (old_names ? "points0.ply style: " : "points.ply style: ") << s.proxy_route << "\n";
    EXPECT_NE(s.proxy_route.find("tie points"), std::string::npos) << s.proxy_route;
    EXPECT_NE(s.proxy_route.find(old_names ? "points0.ply" : "point_cloud.zip:points.ply"), std::string::npos);
    EXPECT_TRUE(s.masks.empty()) << s.masks;
    EXPECT_EQ(s.proxy_route.find("visual hull"), std::string::npos) << s.proxy_route;
    testkit::ExpectSameCameras(ReadBundle(out / "bundle"), ReadBundle(Scene() / "bundle"), 1e-9, 1e-9);
    testkit::ExpectHeldOutViewsLikeTheTruth(out / "bundle", Scene(), 1.0);
  }
}

// --estimate-masks always: a project without masks gets them from its photos (GrabCut seeded by
// the tie points), for the visual hull and the bundle's views. Measured 0.60 dB below
// the truth's views (the points alone: 0.81 dB).
TEST_F(ImportPszTest, EstimatedMasksMakeTheHullAndGoIntoTheBundle) {
  const SceneTiePoints tie = TiePointsOf(Scene(), *model_, 6000, 0);
  TempDir out;
  ImportPszOptions o = OneThreadImport(PointCloudProject(out / "p", *model_, Scene(), tie), out / "bundle");
  o.estimate_masks = MaskEstimation::kAlways;
  const ImportPszSummary s = RunImportPsz(o);
  std::cout << "proxy: " << s.proxy_route << "\nmasks: " << s.masks << "\n";
  EXPECT_NE(s.masks.find(StrCat("estimated by GrabCut from the sparse points for ", model_->images.size(), " photos")),
            std::string::npos) << s.masks;
  EXPECT_NE(s.proxy_route.find("visual hull"), std::string::npos) << s.proxy_route;
  const Bundle imported = ReadBundle(out / "bundle");
  const Bundle truth = ReadBundle(Scene() / "bundle");
  ExpectMasksLikeTheTruth(imported, out / "bundle", 0.1);  // estimates: off by the outline's band at most
  testkit::ExpectSameCameras(imported, truth, 1e-9, 1e-9);
  testkit::ExpectHeldOutViewsLikeTheTruth(out / "bundle", Scene(), 0.8);
}

// masks.zip: into the bundle (through the lens's undistortion), keeping the room's tie
// points out of the proxy, and carving the visual hull that fills and clips it, down to
// the floor (reconstruct's route with masks).
TEST_F(ImportPszTest, MasksZipGoesIntoTheBundleAndKeepsTheRoomOutOfTheProxy) {
  TempDir out;
  const SceneTiePoints tie = TiePointsOf(Scene(), *model_, 6000, 1500);
  const testkit::ZipMembers masks = MasksZip(Scene(), *model_);
  const fs::path psx = WriteNestedProject(
      out / "p", *model_, Scene(), "<point_cloud path=\"point_cloud/point_cloud.zip\"/><masks path=\"masks/masks.zip\"/>",
      {{"point_cloud/point_cloud.zip", PointCloudZip(tie, false)}, {"masks/masks.zip", masks}});
  const ImportPszSummary s = RunImportPsz(OneThreadImport(psx, out / "bundle"));
  std::cout << "proxy: " << s.proxy_route << "\nmasks: " << s.masks << "\n";
  EXPECT_NE(s.masks.find(StrCat(model_->images.size(), " of ", model_->images.size(), " cameras")), std::string::npos);
  // The room's points that 3 or more cameras see are reliable and outside the masks.
  const size_t reliable_at = s.proxy_route.find(" reliable points, ");
  ASSERT_NE(reliable_at, std::string::npos) << s.proxy_route;
  const size_t reliable = std::stoul(s.proxy_route.substr(s.proxy_route.rfind(' ', reliable_at - 1) + 1));
  const size_t inside = std::stoul(s.proxy_route.substr(reliable_at + std::strlen(" reliable points, ")));
  std::cout << "room points seen by 3+ cameras: " << tie.room_seen_by_3 << "\n";
  EXPECT_GE(reliable - inside, tie.room_seen_by_3 * 95 / 100) << s.proxy_route;
  // ... and the object's points at its outline that most of their photos put just outside.
  EXPECT_LE(reliable - inside, tie.room_seen_by_3 + inside / 50) << s.proxy_route;
  EXPECT_NE(s.proxy_route.find("visual hull"), std::string::npos) << s.proxy_route;
  EXPECT_NE(s.proxy_route.find("on a floor under the object"), std::string::npos) << s.proxy_route;
  const Bundle imported = ReadBundle(out / "bundle");
  const Bundle truth = ReadBundle(Scene() / "bundle");
  // The undistorted masks against the truth's (rendered through an ideal lens): equal
  // but for the outline's pixels.
  ExpectMasksLikeTheTruth(imported, out / "bundle", 0.05);
  // Measured 0.42 dB below the truth's views (the bound: 0.5 dB).
  testkit::ExpectSameCameras(imported, truth, 1e-9, 1e-9);
  testkit::ExpectHeldOutViewsLikeTheTruth(out / "bundle", Scene(), 0.5);
  // The proxy ends where the object does (measured: within 3.6% along each axis, the
  // floor carved below it); without the masks the floor's points are meshed too (the
  // cameras' ball keeps the wall out): it reaches 15% or more further.
  const ImportPszSummary b = RunImportPsz(OneThreadImport(PointCloudProject(out / "q", *model_, Scene(), tie), out / "bare"));
  EXPECT_TRUE(b.masks.empty()) << b.masks;
  EXPECT_EQ(b.proxy_route.find("visual hull"), std::string::npos) << b.proxy_route;
  const auto extent = [](const TriangleMesh& mesh) {
    const Aabb box = BoundingBox(mesh);
    return Eigen::Vector3d(box.max - box.min);
  };
  const Eigen::Vector3d object = extent(ReadPly(Scene() / "mesh_gt.ply"));
  const Eigen::Vector3d masked = extent(imported.mesh).cwiseQuotient(object);
  const Eigen::Vector3d unmasked = extent(ReadBundle(out / "bare").mesh).cwiseQuotient(object);
  std::cout << "extent against the object's: with masks " << masked.transpose() << ", without " << unmasked.transpose() << "\n";
  EXPECT_LT(masked.maxCoeff(), 1.05);
  EXPECT_GT(masked.minCoeff(), 0.97);
  EXPECT_GT(unmasked.maxCoeff(), 1.15);
}

// A copied project: the frame names archives that are gone. Said, and the next source used.
TEST_F(ImportPszTest, ProductsTheFrameNamesButLacksAreNotedAndTheNextSourceServes) {
  TempDir out;
  const SceneTiePoints tie = TiePointsOf(Scene(), *model_, 6000, 0);
  const fs::path psx = WriteNestedProject(out / "p", *model_, Scene(),
                                          "<model path=\"model/model.zip\"/><masks path=\"masks/masks.zip\"/>"
                                          "<point_cloud path=\"point_cloud/point_cloud.zip\"/>",
                                          {{"point_cloud/point_cloud.zip", PointCloudZip(tie, false)}});
  const ImportPszSummary s = RunImportPsz(OneThreadImport(psx, out / "bundle"));
  ASSERT_EQ(s.notes.size(), 2u);
  EXPECT_NE(s.notes[0].find("model.zip, which is missing"), std::string::npos) << s.notes[0];
  EXPECT_NE(s.notes[1].find("masks.zip, which are missing"), std::string::npos) << s.notes[1];
  EXPECT_NE(s.proxy_route.find("tie points"), std::string::npos);

}

// Neither a model nor tie points nor masks (a project copied without its point cloud):
// the proxy triangulated from the photos with the imported cameras held fixed, then
// reconstruct's route: masks estimated from the photos, the visual hull; the cameras
// exact. The views: measured 1.07-1.11 dB below the truth's (with the project's masks
// instead: 0.56 dB; with --estimate-masks never, the points alone: 4.10 dB), held to
// the 2 dB. The scene: the CI capture
// pattern (66 photos in 5 rings) at 256 px through an OPENCV lens, as a museum's
// turntable session would give; the 12-photo ring the other tests use leaves too few
// points seen by 3 photos.
TEST(ImportPszTriangulation, WithoutModelOrTiePointsTheProxyIsTriangulatedFromThePhotos) {
  if (!testkit::HaveColmap()) GTEST_SKIP() << "colmap is not installed";
  Progress::SetQuiet(true);
  const fs::path scene = testkit::LensScene("triangulation", "ci");
  const ColmapModel model = ReadColmapModel(scene / "colmap_gt");
  TempDir out;
  const fs::path none = WriteNestedProject(out / "n", model, scene, "", {});
  ImportPszOptions o;
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
  o.project = none;
  o.output = out / "bundle";
  o.threads = 2;
  const ImportPszSummary s = RunImportPsz(o);
  std::cout << "proxy: " << s.proxy_route << "\n";
  ASSERT_EQ(s.proxy_passed_over.size(), 1u);
  EXPECT_NE(s.proxy_passed_over[0].find("no model and no tie points"), std::string::npos) << s.proxy_passed_over[0];
  EXPECT_NE(s.proxy_route.find("triangulated from the photos with the cameras held fixed"), std::string::npos);
  EXPECT_NE(s.proxy_route.find("inside the masks; visual hull"), std::string::npos) << s.proxy_route;
  EXPECT_NE(s.masks.find("estimated by GrabCut"), std::string::npos) << s.masks;
  // --surface auto (the default): both surfaces made, the bundle's own photos chose one.
  EXPECT_NE(s.surface_choice.find("of its own photos left out"), std::string::npos) << s.surface_choice;
  EXPECT_EQ(nlohmann::json::parse(ReadBundle(out / "bundle").provenance.options_json).at("surface_choice"),
            s.surface_choice);
  testkit::ExpectSameCameras(ReadBundle(out / "bundle"), ReadBundle(scene / "bundle"), 1e-9, 1e-9);
  testkit::ExpectHeldOutViewsLikeTheTruth(out / "bundle", scene, 2.0);
  EXPECT_FALSE(fs::exists(out / "bundle.workspace"));
}

TEST_F(ImportPszTest, BrokenProductsAreClearErrorsNamingArchiveAndMember) {
  TempDir out;
  const SceneTiePoints tie = TiePointsOf(Scene(), *model_, 2000, 0);
  const auto expect = [&](const std::string& products,
                          const std::vector<std::pair<std::string, testkit::ZipMembers>>& archives,
                          const std::vector<std::string>& words, const std::string& raw_file = "",
                          const std::string& raw_bytes = "") {
    const fs::path dir = out / ("case" + std::to_string(std::rand()));
    const fs::path psx = WriteNestedProject(dir, *model_, Scene(), products, archives);
    if (!raw_file.empty()) {
      fs::create_directories((dir / "scan.files/3/0" / raw_file).parent_path());
      std::ofstream(dir / "scan.files/3/0" / raw_file, std::ios::binary) << raw_bytes;
    }
    ImportPszOptions o;
    o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
    o.project = psx;
    o.output = out / "bundle";
    const std::string e = ErrorOf(o);
    for (const std::string& w : words) EXPECT_NE(e.find(w), std::string::npos) << "wanted '" << w << "' in: " << e;
    EXPECT_FALSE(fs::exists(out / "bundle"));
    EXPECT_FALSE(fs::exists(out / "bundle.workspace"));
  };
  const std::string model = "<model path=\"model/model.zip\"/>";
  const std::string cloud = "<point_cloud path=\"point_cloud/point_cloud.zip\"/>";
  expect(model, {}, {"model/model.zip", "not a readable zip archive"}, "model/model.zip", "not a zip");
  expect(model, {{"model/model.zip", {{"texture.jpg", "jpeg"}}}}, {"model/model.zip", "holds no PLY mesh"});
  TriangleMesh bad = testkit::UvSphere(Eigen::Vector3d::Zero(), 1.0, 4, 8);
  testkit::ZipMembers bad_model = ModelZip(bad, out / "bad.ply");
  std::string& ply = bad_model[1].second;
  ply.replace(ply.size() - 4, 4, std::string("\xff\xff\x00\x00", 4));  // the last face's last index
  expect(model, {{"model/model.zip", bad_model}}, {"model/model.zip:mesh.ply", "out of range"});
  expect(cloud, {}, {"point_cloud/point_cloud.zip", "not a readable zip archive"}, "point_cloud/point_cloud.zip", "x");
  expect(cloud, {{"point_cloud/point_cloud.zip", {{"readme.txt", "x"}}}}, {"point_cloud.zip", "no points PLY"});
  // Projections of a camera the chunk does not have.
  testkit::ZipMembers unknown = PointCloudZip(tie, false);
  unknown.back().second.insert(unknown.back().second.rfind("</point_cloud>"),
                              "<projections camera_id=\"777\" path=\"p777.ply\"/>");
  unknown.push_back({"p777.ply", unknown[2].second});
  expect(cloud, {{"point_cloud/point_cloud.zip", unknown}}, {"point_cloud.zip:p777.ply", "camera 777"});
  // A track id past the tracks table.
  SceneTiePoints short_tracks = tie;
  testkit::ZipMembers past = PointCloudZip(short_tracks, false);
  past[1].second = PlyTable({"uchar red", "uchar green", "uchar blue"}, 10, [](size_t, std::string& o) { o.append(3, 'x'); });
  expect(cloud, {{"point_cloud/point_cloud.zip", past}}, {"point_cloud.zip:points.ply", "past the 10 tracks"});
}

// EXIF orientation. Agisoft calibrates the pixels as the camera stored them and records
// the EXIF orientation (<orientation>) only to show them. (1) Every photo turned for
// display by another program (OpenImageIO's reorient, as an "auto-rotate" export does):
// turned back by the orientation the project records, the ground truth again. (2) A photo
// as the camera wrote it with an EXIF orientation tag: used as stored. (3) A turned photo
// the project does not say how to turn back: a clear error.
TEST_F(ImportPszTest, PhotosTurnedForDisplayAreTurnedBackAsAgisoftSawThem) {
  TempDir out;
  fs::create_directories(out / "turned");
  for (const auto& [id, image] : model_->images) {
    const Image photo = ReadImage(Scene() / "photos" / image.name);
    OIIO::ImageSpec spec(photo.width, photo.height, photo.channels, OIIO::TypeDesc::FLOAT);
    spec.attribute("Orientation", 6);
    OIIO::ImageBuf buffer(spec);
    buffer.set_pixels(OIIO::ROI(0, photo.width, 0, photo.height, 0, 1, 0, photo.channels), OIIO::TypeDesc::FLOAT,
                      photo.data.data());
    const OIIO::ImageBuf shown = OIIO::ImageBufAlgo::reorient(buffer);
    Image turned(shown.spec().width, shown.spec().height, photo.channels);
    shown.get_pixels(shown.roi(), OIIO::TypeDesc::FLOAT, turned.data.data());
    ASSERT_EQ(turned.width, photo.height);
    WriteImage(out / "turned" / image.name, turned);
  }
  std::string chunk = ChunkXml(*model_, Dialect::kCurrent, "", true);
  std::string oriented = chunk;
  for (size_t at = oriented.find("</transform></camera>"); at != std::string::npos;
       at = oriented.find("</transform></camera>", at + 1)) {
    oriented.insert(at + std::strlen("</transform>"), "<orientation>6</orientation>");
  }
  WriteZip(out / "scan.psz", {{"doc.xml", FlatDocument(oriented)}});
  ImportPszOptions o;
  o.appearance.choice = AppearanceChoice::kNone;  // the cameras and proxy are the subject here
  o.project = out / "scan.psz";
  o.output = out / "bundle";
  o.photos = out / "turned";
  o.mesh = Scene() / "mesh_gt.ply";
  const ImportPszSummary s = RunImportPsz(o);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes[0].find(StrCat(model_->images.size(), " photos turned for display")), std::string::npos) << s.notes[0];
  ExpectGroundTruth(out / "bundle");

  // (2) The first photo as the camera wrote it, with EXIF orientation 6 (a JPEG, its
  // stored path pointing there): used as stored.
  fs::create_directories(out / "exif");
  const ColmapImage& first = model_->images.begin()->second;
  const std::string jpeg = fs::path(first.name).replace_extension(".jpg").string();
  {
    const Image photo = ReadImage(Scene() / "photos" / first.name);
    OIIO::ImageSpec spec(photo.width, photo.height, photo.channels, OIIO::TypeDesc::FLOAT);
    spec.attribute("Orientation", 6);
    spec.attribute("CompressionQuality", 100);
    auto writer = OIIO::ImageOutput::create((out / "exif" / jpeg).string());
    ASSERT_TRUE(writer && writer->open((out / "exif" / jpeg).string(), spec));
    ASSERT_TRUE(writer->write_image(OIIO::TypeDesc::FLOAT, photo.data.data()));
    writer->close();
  }
  for (const auto& [id, image] : model_->images) {
    if (image.name != first.name) fs::copy_file(Scene() / "photos" / image.name, out / "exif" / image.name);
  }
  std::string stored = ChunkXml(*model_, Dialect::kCurrent, "../exif/", true);
  stored.replace(stored.find("../exif/" + first.name), ("../exif/" + first.name).size(), "../exif/" + jpeg);
  fs::create_directories(out / "p2");
  WriteZip(out / "p2/scan.psz", {{"doc.xml", FlatDocument(stored)}});
  o.project = out / "p2/scan.psz";
  o.photos.clear();
  o.output = out / "exif_bundle";
  const ImportPszSummary e = RunImportPsz(o);
  ASSERT_EQ(e.notes.size(), 1u);
  EXPECT_NE(e.notes[0].find("1 photo with an EXIF orientation other than 1: used as stored"), std::string::npos)
      << e.notes[0];
  testkit::ExpectSameCameras(ReadBundle(out / "exif_bundle"), ReadBundle(Scene() / "bundle"), 1e-9, 1e-9);

  // (3) Turned, and the project records orientation 1: refused, naming the photo.
  WriteZip(out / "plain.psz", {{"doc.xml", FlatDocument(chunk)}});
  o.project = out / "plain.psz";
  o.photos = out / "turned";
  o.output = out / "refused";
  const std::string error = ErrorOf(o);
  EXPECT_NE(error.find(first.name), std::string::npos) << error;
  EXPECT_NE(error.find("turned a quarter"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(out / "refused"));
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
  EXPECT_GT(report.mean_psnr_db, 24.0);  // measured 25.47 dB (with masks estimated by GrabCut: 16.02)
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
