#include "pipeline/import/import_psz.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "io/agisoft/agisoft_archive.h"
#include "io/core/atomic_directory.h"
#include "io/core/error.h"
#include "io/core/paths.h"
#include "io/image/image.h"
#include "io/ply/ply.h"
#include "pipeline/colmap/colmap_cli.h"
#include "pipeline/colmap/poisson_proxy.h"
#include "pipeline/colmap/workspace.h"
#include "pipeline/import/photo_bundle.h"

namespace ulr {
namespace fs = std::filesystem;
void ImportPszOptions::Check() const {
  if (project.empty() || output.empty()) throw Error("import-psz: a project and an output are required");
  if (!photos.empty() && !fs::is_directory(photos)) ThrowIn(photos, "not a folder of photos");
  if (!mesh.empty() && !fs::is_regular_file(mesh)) ThrowIn(mesh, "no such mesh file");
  if (holdout_every < 0 || holdout_every == 1) throw Error("--holdout-every: 0 or at least 2");
  if (max_size < 0) throw Error("--max-size: must be >= 0");
  if (chunk < -1) throw Error(StrCat("--chunk: a chunk id (0 or more), or -1 for the active chunk; not ", chunk));
}

namespace {

// Where a camera's photo is: its stored path (relative to the archive that stores it),
// else its file name beside the project, else in --photos; cameras.xml stores only a
// label, with or without the extension.
fs::path FindPhoto(const AgisoftCamera& camera, const fs::path& base, const fs::path& project_folder,
                   const fs::path& photos) {
  std::vector<fs::path> candidates;
  const std::string& stored = camera.photo_path;
  if (!stored.empty()) {
    const fs::path path(stored);
    // Lexically: inside a .psz the folders of inner archives do not exist on disk.
    candidates.push_back(path.is_absolute() ? path : (base / path).lexically_normal());
  }
  const std::string name = AgisoftStoredFileName(stored.empty() ? camera.label : stored);
  for (const fs::path& folder : {project_folder, photos}) {
    if (folder.empty()) continue;
    candidates.push_back(folder / name);
    for (const char* ext : {".jpg", ".JPG", ".jpeg", ".png", ".tif", ".tiff", ".JPEG", ".PNG", ".TIF"}) {
      candidates.push_back(folder / (name + ext));
    }
  }
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
  }
  return {};
}

// The calibration for a photo of another size than the one calibrated (resized since
// alignment): every pixel quantity scales; the aspect must agree.
AgisoftCalibration ScaledTo(const AgisoftCalibration& c, int width, int height, const fs::path& photo) {
  if (width == c.width && height == c.height) return c;
  const double s = static_cast<double>(width) / c.width;
  if (std::abs(s * c.height - height) > 1.0) {
    ThrowIn(photo, StrCat("is ", width, "x", height, " but its camera was calibrated at ", c.width, "x", c.height,
                          " (another aspect: cropped, not resized?)"));
  }
  AgisoftCalibration out = c;
  out.width = width;
  out.height = height;
  out.f *= s;
  out.cx *= s;
  out.cy *= s;
  out.b1 *= s;
  out.b2 *= s;
  return out;
}

// Tie points seen by 3 or more imported cameras, within 2 px of where those cameras put
// them, with normals towards the cameras (as reconstruct does with COLMAP's points).
TriangleMesh OrientedTiePoints(const AgisoftProject& p, const std::map<int, AgisoftCalibration>& calibrations,
                               const std::map<int, Rigid3>& chunk_from_camera) {
  std::map<int64_t, Eigen::Vector3d> xyz;
  for (const AgisoftTiePoint& t : p.tie_points) xyz[t.id] = t.xyz;
  std::map<int64_t, SeenPoint> seen;
  for (const auto& [camera_id, observations] : p.projections) {
    const auto pose = chunk_from_camera.find(camera_id);
    if (pose == chunk_from_camera.end()) continue;
    const AgisoftCalibration& c = calibrations.at(camera_id);
    for (const AgisoftProjection& o : observations) {
      const auto point = xyz.find(o.id);
      if (point == xyz.end()) continue;
      const Eigen::Vector3d x = pose->second.rotation.transpose() * (point->second - pose->second.translation);
      if (!(x.z() > 0) || (AgisoftImageFromCamera(c, x) - o.xy).norm() > 2.0) continue;
      SeenPoint& s = seen[o.id];
      s.xyz = point->second;
      s.seen_from.push_back(pose->second.translation);
    }
  }
  std::vector<SeenPoint> points;
  for (auto& [id, s] : seen) points.push_back(std::move(s));
  return OrientTowardsCameras(points);
}

}  // namespace

ImportPszSummary RunImportPsz(const ImportPszOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  ThrowIfMisplaced({{"the output", options.output}},
                   {{"the project", options.project}, {"--photos", options.photos}, {"--mesh", options.mesh}});
  const AgisoftProject project = LoadAgisoftProject(options.project, options.chunk);
  { AtomicDirectory probe(options.output, {options.force, {kBundleFileName}}); }  // refuse early
  ImportPszSummary summary;
  summary.layout = project.layout;
  summary.cameras = static_cast<int>(project.chunk.cameras.size());

  std::vector<DistortedPhoto> photos;
  std::map<int, AgisoftCalibration> calibrations;
  std::map<int, Rigid3> chunk_from_camera;
  std::vector<std::string> missing;
  for (size_t i = 0; i < project.chunk.cameras.size(); ++i) {
    const AgisoftCamera& camera = project.chunk.cameras[i];
    if (!camera.enabled) {
      ++summary.disabled;
      continue;
    }
    if (!camera.chunk_from_camera) {
      ++summary.not_aligned;
      continue;
    }
    const AgisoftSensor* sensor = project.chunk.FindSensor(camera.sensor_id);
    if (!sensor) ThrowIn(options.project, StrCat("camera '", camera.label, "' names sensor ", camera.sensor_id, ", which does not exist"));
    if (sensor->type != "frame") {
      ThrowIn(options.project, StrCat("sensor '", sensor->label, "' is of type '", sensor->type,
                                      "': not supported (only frame cameras; no fisheye or spherical)"));
    }
    if (!sensor->has_calibration) ThrowIn(options.project, StrCat("sensor '", sensor->label, "' has no calibration"));
    const fs::path photo = FindPhoto(camera, project.photo_bases[i], options.project.parent_path(), options.photos);
    if (photo.empty()) {
      missing.push_back(camera.photo_path.empty() ? camera.label : camera.photo_path);
      continue;
    }
    const ImageInfo info = ReadImageInfo(photo);
    const AgisoftCalibration calibration = ScaledTo(sensor->calibration, info.width, info.height, photo);
    DistortedPhoto p;
    p.name = fs::path(AgisoftStoredFileName(camera.label)).replace_extension().string();
    p.photo = photo;
    p.lens = LensOf(calibration);
    p.lens_key = StrCat(sensor->id, "@", info.width, "x", info.height);
    const Rigid3& pose = *camera.chunk_from_camera;
    p.cam_from_world = {pose.rotation.transpose(), -(pose.rotation.transpose() * pose.translation)};
    calibrations[camera.id] = calibration;
    chunk_from_camera[camera.id] = pose;
    photos.push_back(std::move(p));
  }
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 8; ++i) list += "\n  " + missing[i];
    if (missing.size() > 8) list += StrCat("\n  ... and ", missing.size() - 8, " more");
    if (!options.allow_missing_photos || photos.empty()) {
      ThrowIn(options.project, StrCat(missing.size(), " of ", missing.size() + photos.size(),
                                      " aligned cameras have no photo (looked at the stored paths, beside the "
                                      "project and in --photos):", list,
                                      photos.empty() ? "" : "\npass --photos DIR, or --allow-missing-photos to import the rest"));
    }
    summary.missing_photos = missing;
  }
  if (photos.empty()) ThrowIn(options.project, "has no aligned, enabled camera to import");

  // Cameras of components with different transforms live in different internal frames:
  // then everything goes to world coordinates (re-centred in double when packed).
  bool world_frame = false;
  {
    std::optional<Similarity3> first;
    for (const AgisoftCamera& camera : project.chunk.cameras) {
      if (!chunk_from_camera.count(camera.id)) continue;
      const Similarity3 s = project.chunk.WorldFromChunkFor(camera);
      if (!first) first = s;
      world_frame = world_frame || s != *first;
    }
  }
  if (world_frame) {
    if (options.mesh.empty()) {
      ThrowIn(options.project, "its components have different transforms, so cameras are imported in world "
                               "coordinates; pass --mesh FILE in world coordinates");
    }
    size_t i = 0;
    for (const AgisoftCamera& camera : project.chunk.cameras) {
      if (!chunk_from_camera.count(camera.id) || i >= photos.size()) continue;
      const Similarity3 s = project.chunk.WorldFromChunkFor(camera);
      photos[i].cam_from_world = s.CamFromReference(Inverse(chunk_from_camera.at(camera.id)));
      ++i;
    }
  }

  // Proxy: the user's mesh (chunk coordinates), else the project's tie points.
  TriangleMesh mesh;
  if (!options.mesh.empty()) {
    mesh = ReadPly(options.mesh);
    summary.proxy_route = "--mesh " + options.mesh.string();
  } else {
    const TriangleMesh cloud = OrientedTiePoints(project, calibrations, chunk_from_camera);
    if (cloud.vertices.size() < 100) {
      ThrowIn(options.project, StrCat("has ", cloud.vertices.size(), " usable tie points (seen by 3 cameras within "
                                      "2 px): too few for a proxy mesh; pass --mesh FILE (chunk coordinates)"));
    }
    const fs::path workspace = PrepareWorkspace(options.output);
    const std::string threads = std::to_string(WorkerThreads(options.threads));
    const PoissonProxy poisson = MeshWithPoisson(FindColmap(), cloud, cloud, {}, workspace, threads, false);
    mesh = poisson.mesh;
    summary.proxy_route = StrCat("the project's tie points (", cloud.vertices.size(), " seen by 3+ cameras) + ",
                                 poisson.route);
  }

  Provenance provenance;
  provenance.command = "ulr import-psz";
  provenance.ulr_version = ULR_VERSION;
  provenance.inputs = {options.project.string()};
  nlohmann::json world = nullptr;
  if (project.chunk.world_from_chunk) {
    const Similarity3& s = *project.chunk.world_from_chunk;
    world = {{"rotation", {s.rotation(0, 0), s.rotation(0, 1), s.rotation(0, 2), s.rotation(1, 0), s.rotation(1, 1),
                           s.rotation(1, 2), s.rotation(2, 0), s.rotation(2, 1), s.rotation(2, 2)}},
             {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}},
             {"scale", s.scale}};
  }
  provenance.options_json = nlohmann::json{{"layout", project.layout},
                                           {"chunk", project.chunk.id},
                                           {"frame", world_frame ? "world" : "chunk"},
                                           {"proxy", summary.proxy_route},
                                           // world = scale * rotation * chunk + translation; the
                                           // bundle's frame is the chunk's (plus its origin)
                                           {"world_from_chunk", world},
                                           {"not_aligned", summary.not_aligned},
                                           {"disabled", summary.disabled},
                                           {"missing_photos", summary.missing_photos.size()}}
                                .dump();
  AtomicDirectory out(options.output, {options.force, {kBundleFileName}});
  const Bundle bundle = WriteBundleFromPhotos(photos, mesh, {options.holdout_every, options.max_size}, out.staging(),
                                              provenance);
  out.Commit();
  summary.output = out.destination();
  summary.imported = static_cast<int>(bundle.views.size() + bundle.heldout_views.size());
  summary.heldout = static_cast<int>(bundle.heldout_views.size());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ulr
