#include "io/bundle/bundle.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "io/core/error.h"
#include "io/image/image.h"
#include "io/ply/ply.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using testkit::TempDir;

TriangleMesh Tetrahedron() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

Rigid3 SomePose(double angle) {
  Rigid3 pose;
  pose.rotation = Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  pose.translation = Eigen::Vector3d(0.1 * angle, -0.7, 4.0 + 1.0 / 3.0);
  return pose;
}

// A valid bundle on disk with `views` views of 40x30, a mask on the first.
Bundle WriteSmallBundle(const fs::path& dir, int views = 3) {
  fs::create_directories(dir / "images");
  Bundle bundle;
  bundle.origin = Eigen::Vector3d(4.1e6, -3.3e6, 3.7e6 + 0.123456789);
  bundle.scene = {{0.25, 0.25, 0.25}, 1.5, {0, 0, 1}};
  bundle.mesh = Tetrahedron();
  bundle.provenance = {"ulr test", "0", {"in"}, {{"colmap", "3.8"}}, R"({"alpha":16})"};
  for (int i = 0; i < views; ++i) {
    BundleView v;
    v.name = StrCat("v", i);
    v.image = fs::path("images") / (v.name + ".png");
    v.camera = {40, 30, 35.0 + i, 36.0 + 1.0 / 7.0, 20.25, 14.75};
    v.cam_from_local = SomePose(0.1 + i);
    WriteImage(dir / v.image, Image(40, 30, 3, 0.5f));
    if (i == 0) {
      v.mask = "images/v0_mask.png";
      WriteImage(dir / v.mask, Image(40, 30, 1, 1.0f));
    }
    bundle.views.push_back(v);
  }
  BundleView held = bundle.views.back();
  held.name = "held";
  bundle.heldout_views.push_back(held);
  WriteBundle(bundle, dir);
  return bundle;
}

using testkit::ReadText;
using testkit::WriteText;

// Edits bundle.json with a regex and expects ReadBundle to fail mentioning `expected`.
void ExpectReadFails(const fs::path& dir, const std::string& expected) {
  try {
    ReadBundle(dir);
    FAIL() << "expected an error mentioning '" << expected << "'";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

void EditJson(const fs::path& dir, const std::string& pattern, const std::string& replacement) {
  const fs::path file = dir / "bundle.json";
  const std::string before = ReadText(file);
  const std::string after = std::regex_replace(before, std::regex(pattern), replacement,
                                               std::regex_constants::format_first_only);
  ASSERT_NE(before, after) << "pattern not found: " << pattern;
  WriteText(file, after);
}

TEST(Bundle, RoundTripIsExact) {
  TempDir tmp;
  const Bundle written = WriteSmallBundle(tmp.path());
  const Bundle read = ReadBundle(tmp.path());
  EXPECT_EQ(read.origin, written.origin);  // double precision survives the JSON
  EXPECT_EQ(read.scene.center, written.scene.center);
  EXPECT_EQ(read.scene.radius, written.scene.radius);
  EXPECT_EQ(read.scene.up, written.scene.up);
  ASSERT_EQ(read.views.size(), written.views.size());
  for (size_t i = 0; i < read.views.size(); ++i) {
    const BundleView& a = read.views[i];
    const BundleView& b = written.views[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.image, b.image);
    EXPECT_EQ(a.mask, b.mask);
    EXPECT_EQ(a.camera.fx, b.camera.fx);
    EXPECT_EQ(a.camera.fy, b.camera.fy);
    EXPECT_EQ(a.camera.cx, b.camera.cx);
    EXPECT_EQ(a.camera.cy, b.camera.cy);
    EXPECT_EQ(a.camera.width, b.camera.width);
    EXPECT_EQ(a.cam_from_local.rotation, b.cam_from_local.rotation);
    EXPECT_EQ(a.cam_from_local.translation, b.cam_from_local.translation);
  }
  ASSERT_EQ(read.heldout_views.size(), 1u);
  EXPECT_EQ(read.heldout_views[0].name, "held");
  EXPECT_EQ(read.mesh.faces, written.mesh.faces);
  EXPECT_EQ(read.mesh.vertices, written.mesh.vertices);
  EXPECT_EQ(read.provenance.command, "ulr test");
  EXPECT_EQ(read.provenance.versions.at("colmap"), "3.8");
  EXPECT_EQ(read.provenance.options_json, R"({"alpha":16})");
}

TEST(Bundle, RejectsMissingImage) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  fs::remove(tmp / "images/v1.png");
  ExpectReadFails(tmp.path(), "views[1].image: missing file");
}

TEST(Bundle, RejectsUnreadableImage) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  WriteText(tmp / "images/v2.png", "this is not a png");
  ExpectReadFails(tmp.path(), "views[2].image");
}

TEST(Bundle, RejectsImageOfWrongSize) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  WriteImage(tmp / "images/v1.png", Image(41, 30, 3));
  ExpectReadFails(tmp.path(), "is 41x30 but the view states 40x30");
}

TEST(Bundle, RejectsMaskOfWrongSize) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  WriteImage(tmp / "images/v0_mask.png", Image(20, 15, 1));
  ExpectReadFails(tmp.path(), "views[0].mask");
}

TEST(Bundle, RejectsNonOrthonormalRotation) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  // Scale the first rotation entry: still finite, no longer a rotation.
  EditJson(tmp.path(), R"("R": \[\s*\[\s*(-?[0-9.e-]+))", R"("R": [[ 1.5)");
  ExpectReadFails(tmp.path(), "views[0].R: rotation is not orthonormal");
}

TEST(Bundle, RejectsReflection) {
  TempDir tmp;
  Bundle b = WriteSmallBundle(tmp.path());
  b.views[1].cam_from_local.rotation.row(2) *= -1.0;
  EXPECT_THROW(WriteBundle(b, tmp.path()), Error);
}

TEST(Bundle, RejectsNonFinitePose) {
  TempDir tmp;
  Bundle b = WriteSmallBundle(tmp.path());
  b.views[0].cam_from_local.translation.x() = std::numeric_limits<double>::quiet_NaN();
  try {
    WriteBundle(b, tmp.path());
    FAIL() << "a NaN translation was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("views[0].t: translation is not finite"), std::string::npos)
        << e.what();
  }
  // JSON has no NaN; a reader sees a string or null there.
  EditJson(tmp.path(), R"("t": \[\s*(-?[0-9.e-]+))", R"("t": [ "NaN")");
  ExpectReadFails(tmp.path(), "views[0].t: expected numbers");
}

TEST(Bundle, RejectsNonPositiveFocal) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  EditJson(tmp.path(), R"("fx": [0-9.e]+)", R"("fx": -1.0)");
  ExpectReadFails(tmp.path(), "views[0].fx: focal length must be > 0");
  EditJson(tmp.path(), R"("fx": -1.0)", R"("fx": 0)");
  ExpectReadFails(tmp.path(), "views[0].fx: focal length must be > 0");
}

TEST(Bundle, RejectsMeshWithoutFaces) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  TriangleMesh points = Tetrahedron();
  points.faces.clear();
  WritePly(tmp / "mesh.ply", points);
  ExpectReadFails(tmp.path(), "mesh has no faces");
}

TEST(Bundle, RejectsUnknownVersion) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  EditJson(tmp.path(), R"("version": 1)", R"("version": 2)");
  ExpectReadFails(tmp.path(), "version: unknown bundle version 2");
}

TEST(Bundle, RejectsMissingFieldNamingIt) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  EditJson(tmp.path(), R"("cy": [0-9.e]+,?)", "");
  ExpectReadFails(tmp.path(), "views[0].cy: missing");
}

TEST(Bundle, RejectsPathsLeavingTheBundle) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  EditJson(tmp.path(), R"("image": "images/v0.png")", R"("image": "../v0.png")");
  ExpectReadFails(tmp.path(), "views[0].image: must not leave the bundle");
}

TEST(Bundle, RejectsMalformedJsonAndMissingDirectory) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  WriteText(tmp / "bundle.json", "{ \"format\": ");
  ExpectReadFails(tmp.path(), "bundle.json: malformed JSON");
  ExpectReadFails(tmp / "nowhere", "not a bundle directory");
}

// Hostile numbers and files: an integer past int is refused, not wrapped (2^32 + 128
// would read as 128); a number past double's range is malformed JSON naming the file;
// bundle.json as a folder is named, not a stream error.
TEST(Bundle, RejectsHostileNumbersAndAFolderForAFile) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  const std::string good = ReadText(tmp / "bundle.json");
  EditJson(tmp.path(), R"("width": [0-9]+)", R"("width": 4294967424)");
  ExpectReadFails(tmp.path(), "views[0].width: out of range (4294967424)");
  WriteText(tmp / "bundle.json", good);
  EditJson(tmp.path(), R"("width": [0-9]+)", R"("width": -4294967296)");
  ExpectReadFails(tmp.path(), "views[0].width: out of range (-4294967296)");
  WriteText(tmp / "bundle.json", good);
  EditJson(tmp.path(), R"("fx": [0-9.e]+)", R"("fx": 1e999)");
  ExpectReadFails(tmp.path(), "bundle.json: malformed JSON");
  fs::remove(tmp / "bundle.json");
  fs::create_directory(tmp / "bundle.json");
  ExpectReadFails(tmp.path(), "bundle.json: is not a file");
}

// A view's appearance gain goes through the JSON exactly, a bundle without the field
// reads as gain 1 (and is written without it), and a gain that is no gain is refused
// naming the view: NaN (null in JSON), 0, negative, 1e30.
TEST(Bundle, AViewsGainRoundTripsAndHostileGainsAreRefused) {
  TempDir tmp;
  Bundle bundle = WriteSmallBundle(tmp.path());
  EXPECT_EQ(ReadText(tmp / "bundle.json").find("\"gain\""), std::string::npos) << "gain 1 is not written";
  EXPECT_EQ(ReadBundle(tmp.path()).views[1].gain, Eigen::Vector3d::Ones());
  bundle.views[1].gain = Eigen::Vector3d(0.8, 1.0 / 3.0, 1.07);
  WriteBundle(bundle, tmp.path());
  const Bundle read = ReadBundle(tmp.path());
  EXPECT_EQ(read.views[1].gain, bundle.views[1].gain);
  EXPECT_EQ(read.views[0].gain, Eigen::Vector3d::Ones());
  const std::string good = ReadText(tmp / "bundle.json");
  for (const char* bad : {"null", "0", "-0.5", "1e30"}) {
    WriteText(tmp / "bundle.json", good);
    EditJson(tmp.path(), R"("gain": \[[^\]]*\])", std::string("\"gain\": [1, ") + bad + ", 1]");
    ExpectReadFails(tmp.path(), "views[1].gain");
  }
  WriteText(tmp / "bundle.json", good);
  bundle.views[2].gain = Eigen::Vector3d(1.0, 0.0, 1.0);
  try {
    WriteBundle(bundle, tmp.path());
    ADD_FAILURE() << "a gain of 0 was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("views[2].gain"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadText(tmp / "bundle.json"), good) << "the bundle on disk is kept";
}

// A change of gains rewrites bundle.json alone: the mesh file keeps its bytes (and its
// time), a hostile gain writes nothing, and a bundle whose mesh file is gone is refused.
TEST(Bundle, WriteBundleJsonRewritesTheJsonAlone) {
  TempDir tmp;
  Bundle bundle = WriteSmallBundle(tmp.path());
  const fs::path mesh = tmp / bundle.mesh_file.string();
  const std::string mesh_bytes = ReadText(mesh);
  const auto mesh_time = fs::last_write_time(mesh);
  bundle.views[0].gain = Eigen::Vector3d(1.2, 1.1, 0.9);
  bundle.mesh.vertices.front() += Eigen::Vector3d(0.01, 0.0, 0.0);  // not written by WriteBundleJson
  WriteBundleJson(bundle, tmp.path());
  EXPECT_EQ(ReadText(mesh), mesh_bytes);
  EXPECT_EQ(fs::last_write_time(mesh), mesh_time);
  EXPECT_EQ(ReadBundle(tmp.path()).views[0].gain, bundle.views[0].gain);
  const std::string good = ReadText(tmp / "bundle.json");
  bundle.views[1].gain = Eigen::Vector3d(1.0, std::nan(""), 1.0);
  EXPECT_THROW(WriteBundleJson(bundle, tmp.path()), Error);
  EXPECT_EQ(ReadText(tmp / "bundle.json"), good);
  bundle.views[1].gain = Eigen::Vector3d::Ones();
  fs::remove(mesh);
  EXPECT_THROW(WriteBundleJson(bundle, tmp.path()), Error);
  EXPECT_EQ(ReadText(tmp / "bundle.json"), good);
}

TEST(Bundle, RejectsDuplicateViewNames) {
  TempDir tmp;
  Bundle b = WriteSmallBundle(tmp.path());
  b.views[2].name = b.views[0].name;
  EXPECT_THROW(WriteBundle(b, tmp.path()), Error);
}

TEST(Bundle, ErrorsNameTheFile) {
  TempDir tmp;
  WriteSmallBundle(tmp.path());
  fs::remove(tmp / "images/v0.png");
  try {
    ReadBundle(tmp.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((tmp / "bundle.json").string()), std::string::npos);
  }
}

}  // namespace
}  // namespace ulr
