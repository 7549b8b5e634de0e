#include "io/bundle/bundle.h"

#include <cmath>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "io/bundle/camera_json.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/image/image.h"
#include "io/ply/ply.h"

namespace ulr {
namespace fs = std::filesystem;
using nlohmann::json;
// Written in a fixed, human order (format and version first), read in any order.
using OrderedJson = nlohmann::ordered_json;

namespace {

constexpr const char* kFormatName = "ulr-lumigraph-bundle";

// Bundle paths stay inside the bundle: relative, no "..".
fs::path CheckRelativePath(const std::string& text, const fs::path& file,
                           const std::string& field) {
  const fs::path path(text);
  if (text.empty()) ThrowIn(file, field, "empty path");
  if (path.is_absolute()) ThrowIn(file, field, StrCat("must be relative to the bundle: ", text));
  for (const fs::path& part : path) {
    if (part == "..") ThrowIn(file, field, StrCat("must not leave the bundle: ", text));
  }
  return path;
}

void CheckRotation(const Eigen::Matrix3d& rotation, const fs::path& file,
                   const std::string& field) {
  if (!rotation.allFinite()) ThrowIn(file, field, "rotation is not finite");
  const double error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity())
                           .cwiseAbs()
                           .maxCoeff();
  if (error > kRotationTolerance) {
    ThrowIn(file, field, StrCat("rotation is not orthonormal (|R^T R - I| = ", error, ")"));
  }
  if (rotation.determinant() < 0.0) {
    ThrowIn(file, field, "rotation is a reflection (determinant -1)");
  }
}

void CheckImageFile(const fs::path& directory, const fs::path& relative, int width, int height,
                    const fs::path& file, const std::string& field) {
  const fs::path path = directory / relative;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ThrowIn(file, field, StrCat("missing file ", path.string()));
  ImageInfo info;
  try {
    info = ReadImageInfo(path);
  } catch (const Error& e) {
    ThrowIn(file, field, e.what());
  }
  if (info.width != width || info.height != height) {
    ThrowIn(file, field,
            StrCat(path.string(), " is ", info.width, "x", info.height, " but the view states ",
                   width, "x", height));
  }
}

BundleView ParseView(const JsonReader& in, const json& j, const std::string& field) {
  BundleView view;
  view.name = in.String(j, "name", field);
  view.image = CheckRelativePath(in.String(j, "image", field), in.file(), field + ".image");
  if (j.contains("mask") && !j["mask"].is_null()) {
    view.mask = CheckRelativePath(in.String(j, "mask", field), in.file(), field + ".mask");
  }
  view.camera = ReadCameraJson(in, j, field);
  view.cam_from_local = ReadPoseJson(in, j, field);
  if (j.contains("gain")) view.gain = in.Vector3(j, "gain", field);
  return view;
}

OrderedJson ViewToJson(const BundleView& view) {
  OrderedJson j = {{"name", view.name}, {"image", view.image.generic_string()}};
  if (!view.mask.empty()) j["mask"] = view.mask.generic_string();
  AppendCameraJson(view.camera, view.cam_from_local, j);
  if (view.gain != Eigen::Vector3d::Ones()) j["gain"] = {view.gain.x(), view.gain.y(), view.gain.z()};
  return j;
}

void CheckScene(const SceneFrame& scene, const fs::path& file) {
  if (!scene.center.allFinite()) ThrowIn(file, "scene.center", "not finite");
  if (!(scene.radius > 0.0) || !std::isfinite(scene.radius)) {
    ThrowIn(file, "scene.radius", StrCat("must be > 0 (got ", scene.radius, ")"));
  }
  if (!scene.up.allFinite() || std::abs(scene.up.norm() - 1.0) > 1e-6) {
    ThrowIn(file, "scene.up", "must be a unit vector");
  }
}

void CheckAllViews(const Bundle& bundle, const fs::path& directory, const fs::path& file) {
  std::set<std::string> names;
  const auto check_list = [&](const std::vector<BundleView>& views, const std::string& key) {
    for (size_t i = 0; i < views.size(); ++i) {
      const std::string field = StrCat(key, "[", i, "]");
      CheckView(views[i], directory, file, field);
      if (!names.insert(views[i].name).second) {
        ThrowIn(file, field + ".name", StrCat("duplicate view name '", views[i].name, "'"));
      }
    }
  };
  check_list(bundle.views, "views");
  check_list(bundle.heldout_views, "heldout_views");
  if (bundle.views.empty()) ThrowIn(file, "views", "a bundle needs at least one view");
}

void CheckMesh(const TriangleMesh& mesh, const fs::path& mesh_path) {
  if (mesh.faces.empty()) ThrowIn(mesh_path, "mesh has no faces (a proxy surface is required)");
}

}  // namespace

void CheckCameraAndPose(const PinholeCamera& c, const Rigid3& cam_from_local,
                        const fs::path& json_file, const std::string& field) {
  if (c.width <= 0 || c.height <= 0) {
    ThrowIn(json_file, field + ".width", StrCat("image size must be positive (got ", c.width, "x",
                                                c.height, ")"));
  }
  if (!(c.fx > 0.0) || !std::isfinite(c.fx)) {
    ThrowIn(json_file, field + ".fx", StrCat("focal length must be > 0 (got ", c.fx, ")"));
  }
  if (!(c.fy > 0.0) || !std::isfinite(c.fy)) {
    ThrowIn(json_file, field + ".fy", StrCat("focal length must be > 0 (got ", c.fy, ")"));
  }
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) {
    ThrowIn(json_file, field + ".cx", "principal point is not finite");
  }
  CheckRotation(cam_from_local.rotation, json_file, field + ".R");
  if (!cam_from_local.translation.allFinite()) {
    ThrowIn(json_file, field + ".t", "translation is not finite");
  }
}

void CheckView(const BundleView& view, const fs::path& directory, const fs::path& json_file,
               const std::string& field) {
  if (view.name.empty()) ThrowIn(json_file, field + ".name", "empty");
  const PinholeCamera& c = view.camera;
  CheckCameraAndPose(c, view.cam_from_local, json_file, field);
  for (int k = 0; k < 3; ++k) {
    if (!(view.gain[k] >= kMinViewGain && view.gain[k] <= kMaxViewGain)) {
      ThrowIn(json_file, field + ".gain",
              StrCat("each channel's gain must be in [1/1024, 1024] (got ", view.gain[k], ")"));
    }
  }
  CheckImageFile(directory, view.image, c.width, c.height, json_file, field + ".image");
  if (!view.mask.empty()) {
    CheckImageFile(directory, view.mask, c.width, c.height, json_file, field + ".mask");
  }
}

Bundle ReadBundle(const fs::path& directory) {
  const fs::path file = directory / kBundleFileName;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) ThrowIn(directory, "not a bundle directory (missing)");
  const json root = ParseJsonFile(file, "cannot open (is this a lumigraph bundle?)");
  const JsonReader in(file);
  if (!root.is_object()) ThrowIn(file, "top level must be a JSON object");
  if (in.String(root, "format", "") != kFormatName) {
    ThrowIn(file, "format", StrCat("expected \"", kFormatName, "\""));
  }
  const int version = in.Integer(root, "version", "");
  if (version != kBundleFormatVersion) {
    ThrowIn(file, "version",
            StrCat("unknown bundle version ", version, " (this ulr reads version ",
                   kBundleFormatVersion, ")"));
  }

  Bundle bundle;
  bundle.origin = in.Vector3(root, "origin", "");
  const json& scene = in.Member(root, "scene", "");
  bundle.scene.center = in.Vector3(scene, "center", "scene");
  bundle.scene.radius = in.Number(scene, "radius", "scene");
  bundle.scene.up = in.Vector3(scene, "up", "scene");
  CheckScene(bundle.scene, file);
  bundle.mesh_file = CheckRelativePath(in.String(root, "mesh", ""), file, "mesh");

  const auto parse_list = [&](const char* key, std::vector<BundleView>& out) {
    if (!root.contains(key)) return;
    const json& list = root[key];
    if (!list.is_array()) ThrowIn(file, key, "expected an array");
    for (size_t i = 0; i < list.size(); ++i) {
      out.push_back(ParseView(in, list[i], StrCat(key, "[", i, "]")));
    }
  };
  if (!root.contains("views")) ThrowIn(file, "views", "missing");
  parse_list("views", bundle.views);
  parse_list("heldout_views", bundle.heldout_views);
  CheckAllViews(bundle, directory, file);

  if (root.contains("provenance") && root["provenance"].is_object()) {
    const json& p = root["provenance"];
    bundle.provenance.command = p.value("command", "");
    bundle.provenance.ulr_version = p.value("ulr_version", "");
    bundle.provenance.inputs = p.value("inputs", std::vector<std::string>{});
    bundle.provenance.versions = p.value("versions", std::map<std::string, std::string>{});
    if (p.contains("options")) bundle.provenance.options_json = p["options"].dump();
  }

  const fs::path mesh_path = directory / bundle.mesh_file;
  if (!fs::is_regular_file(mesh_path, ec)) ThrowIn(file, "mesh", StrCat("missing file ", mesh_path.string()));
  bundle.mesh = ReadPly(mesh_path);
  CheckMesh(bundle.mesh, mesh_path);
  return bundle;
}

namespace {

// bundle.json's text, once the bundle is checked as ReadBundle would check it.
std::string CheckedBundleJson(const Bundle& bundle, const fs::path& directory) {
  const fs::path file = directory / kBundleFileName;
  CheckRelativePath(bundle.mesh_file.generic_string(), file, "mesh");
  if (!bundle.origin.allFinite()) ThrowIn(file, "origin", "not finite");
  CheckScene(bundle.scene, file);
  CheckAllViews(bundle, directory, file);
  CheckMesh(bundle.mesh, directory / bundle.mesh_file);

  OrderedJson root;
  root["format"] = kFormatName;
  root["version"] = kBundleFormatVersion;
  root["origin"] = VectorJson(bundle.origin);
  root["scene"] = {{"center", VectorJson(bundle.scene.center)},
                   {"radius", bundle.scene.radius},
                   {"up", VectorJson(bundle.scene.up)}};
  root["mesh"] = bundle.mesh_file.generic_string();
  root["views"] = OrderedJson::array();
  for (const BundleView& v : bundle.views) root["views"].push_back(ViewToJson(v));
  root["heldout_views"] = OrderedJson::array();
  for (const BundleView& v : bundle.heldout_views) root["heldout_views"].push_back(ViewToJson(v));
  OrderedJson provenance = {{"command", bundle.provenance.command},
                     {"ulr_version", bundle.provenance.ulr_version},
                     {"inputs", bundle.provenance.inputs},
                     {"versions", bundle.provenance.versions}};
  if (!bundle.provenance.options_json.empty()) {
    provenance["options"] = OrderedJson::parse(bundle.provenance.options_json);
  }
  root["provenance"] = provenance;
  return root.dump(2) + "\n";
}

}  // namespace

void WriteBundle(const Bundle& bundle, const fs::path& directory) {
  const std::string json = CheckedBundleJson(bundle, directory);
  fs::create_directories((directory / bundle.mesh_file).parent_path());
  WritePly(directory / bundle.mesh_file, bundle.mesh);
  WriteFileAtomically(directory / kBundleFileName, json);
}

void WriteBundleJson(const Bundle& bundle, const fs::path& directory) {
  const std::string json = CheckedBundleJson(bundle, directory);
  if (!fs::is_regular_file(directory / bundle.mesh_file)) ThrowIn(directory / bundle.mesh_file, "no such mesh file");
  WriteFileAtomically(directory / kBundleFileName, json);
}

}  // namespace ulr
