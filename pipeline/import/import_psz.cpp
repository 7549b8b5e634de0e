#include "pipeline/import/import_psz.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <map>
#include <optional>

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
#include "io/core/atomic_file.h"
#include "io/core/format.h"
#include "io/geometry/mesh_simplification.h"
#include "io/geometry/surface_distance.h"
#include "pipeline/eval/proxy_choice.h"
#include "io/image/mask.h"
#include "pipeline/import/known_pose_points.h"
#include "pipeline/import/photo_bundle.h"
#include "pipeline/proxy/mask_estimate.h"
#include "pipeline/proxy/proxy_points.h"
#include "pipeline/proxy/sparse_proxy.h"
#include "pipeline/provenance.h"

namespace ulr {
namespace fs = std::filesystem;
void ImportPszOptions::Check() const {
  if (project.empty() || output.empty()) throw Error("import-psz: a project and an output are required");
  if (!photos.empty() && !fs::is_directory(photos)) ThrowIn(photos, "not a folder of photos");
  if (!mesh.empty() && !fs::is_regular_file(mesh)) ThrowIn(mesh, "no such mesh file");
  if (holdout_every < 0 || holdout_every == 1) throw Error("--holdout-every: 0 or at least 2");
  if (max_size < 0) throw Error("--max-size: must be >= 0");
  if (chunk < -1) throw Error(StrCat("--chunk: a chunk id (0 or more), or -1 for the active chunk; not ", chunk));
  if (estimate_masks != "auto" && estimate_masks != "always" && estimate_masks != "never") {
    throw Error(StrCat("--estimate-masks: '", estimate_masks, "' (choose auto, always or never)"));
  }
  ParseProxySurface(surface);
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
    for (const fs::path& candidate : WithEachPhotoExtension(folder / name)) candidates.push_back(candidate);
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

// A photo as Agisoft used it. Agisoft calibrates the pixels as the camera stored them and
// keeps the EXIF orientation only to show them (the <orientation> it records), so a
// photo whose size matches its sensor is used as stored whatever its EXIF says. A photo
// whose width and height are swapped against its sensor was turned by another program
// (an "auto-rotate" export): turned back by the orientation the project records, else by
// its own EXIF tag; with neither, a clear error.
struct PhotoOnDisk {
  int width = 0;            // the size once turned back
  int height = 0;
  int turned = 1;           // the orientation to undo (1: none)
  int exif_orientation = 1;
};
PhotoOnDisk AsAgisoftSawIt(const fs::path& photo, const AgisoftCamera& camera, const AgisoftCalibration& sensor) {
  const PhotoMetadata m = ReadPhotoMetadata(photo);
  PhotoOnDisk out{m.width, m.height, 1, m.orientation};
  const bool sensor_landscape = sensor.width > sensor.height, photo_landscape = m.width > m.height;
  if (sensor.width == sensor.height || m.width == m.height || sensor_landscape == photo_landscape) return out;
  const auto quarter_turn = [](int code) { return code >= 5 && code <= 8; };
  const int code = quarter_turn(camera.orientation) ? camera.orientation : m.orientation;
  if (!quarter_turn(code)) {
    ThrowIn(photo, StrCat("is ", m.width, "x", m.height, " but its camera was calibrated at ", sensor.width, "x",
                          sensor.height, ": turned a quarter, and neither the project (orientation ", camera.orientation,
                          ") nor the photo's EXIF (orientation ", m.orientation,
                          ") says which way; use the photo as the camera wrote it"));
  }
  out.turned = code;
  std::swap(out.width, out.height);
  return out;
}

// The project's tie points as a COLMAP model of the undistorted blend views (the frame
// the proxy route reads: reconstruct's), each observation kept where the camera puts the
// point within 2 px of where Agisoft measured it (`calibrations`: at the sensor's size),
// and placed where the view's pinhole camera puts the point; a point's error is the mean
// of those distances.
ColmapModel TiePointModel(const AgisoftProject& p, const std::map<int, AgisoftCalibration>& calibrations,
                          const std::map<int, Rigid3>& chunk_from_camera, const std::vector<BundleView>& views,
                          const std::map<std::string, int>& camera_of_view) {
  ColmapModel model;
  std::map<int, uint32_t> image_of_camera;
  for (size_t i = 0; i < views.size(); ++i) {
    const uint32_t id = static_cast<uint32_t>(i + 1);
    model.cameras[id] = {id, AsPinholeIntrinsics(views[i].camera)};
    ColmapImage image;
    image.image_id = id;
    image.camera_id = id;
    image.name = views[i].image.filename().string();
    image.SetCamFromWorld(views[i].cam_from_local);
    model.images[id] = image;
    image_of_camera[camera_of_view.at(views[i].name)] = id;
  }
  std::map<int64_t, Eigen::Vector3d> xyz;
  for (const AgisoftTiePoint& t : p.tie_points) xyz[t.id] = t.xyz;
  std::map<int64_t, double> error_sum;
  for (const auto& [camera_id, observations] : p.projections) {
    const auto image_id = image_of_camera.find(camera_id);
    if (image_id == image_of_camera.end()) continue;
    ColmapImage& image = model.images.at(image_id->second);
    const Rigid3& pose = chunk_from_camera.at(camera_id);
    const AgisoftCalibration& c = calibrations.at(camera_id);
    const PinholeCamera& pinhole = views[image_id->second - 1].camera;
    for (const AgisoftProjection& o : observations) {
      const auto point = xyz.find(o.id);
      if (point == xyz.end()) continue;
      const Eigen::Vector3d x = pose.rotation.transpose() * (point->second - pose.translation);
      if (!(x.z() > 0)) continue;
      const double error = (AgisoftImageFromCamera(c, x) - o.xy).norm();
      if (!(error <= 2.0)) continue;
      ColmapPoint3D& p3 = model.points3D[static_cast<uint64_t>(o.id)];
      p3.point3D_id = static_cast<uint64_t>(o.id);
      p3.xyz = point->second;
      p3.rgb = {128, 128, 128};
      p3.track.push_back({image.image_id, static_cast<uint32_t>(image.points2D.size())});
      image.points2D.push_back({pinhole.Project(x), static_cast<uint64_t>(o.id)});
      error_sum[o.id] += error;
    }
  }
  for (auto& [id, point] : model.points3D) point.error = error_sum[static_cast<int64_t>(id)] / static_cast<double>(point.track.size());
  return model;
}

// The import's scratch folder, made when first needed; the default one (OUTPUT.workspace)
// goes when the import ends, whichever way, a folder the user named stays.
class ImportWorkspace {
 public:
  ImportWorkspace(const fs::path& output, const fs::path& requested) : output_(output), requested_(requested) {}
  ~ImportWorkspace() {
    if (!path_.empty() && requested_.empty()) {
      std::error_code ignored;
      fs::remove_all(path_, ignored);
    }
  }
  ImportWorkspace(const ImportWorkspace&) = delete;
  ImportWorkspace& operator=(const ImportWorkspace&) = delete;
  const fs::path& Path() {
    if (path_.empty()) path_ = PrepareWorkspace(output_, requested_);
    return path_;
  }

 private:
  fs::path output_, requested_, path_;
};

std::string Plural(size_t n, const char* one, const char* many) { return StrCat(n, " ", n == 1 ? one : many); }

// For a project without masks: the object's masks estimated from the undistorted views
// (proxy/mask_estimate.h, seeded by `model`'s points where the cameras look, as
// reconstruct seeds them) into the workspace for the proxy, and into the bundle as its
// views' masks (within the lens's valid area where it has one). Nothing when the
// cameras do not look at one place.
void EstimateMasks(const ColmapModel& model, const fs::path& staging, const fs::path& workspace,
                   UndistortedPhotos& undistorted, PointProxyInputs& in, ImportPszSummary& summary) {
  const fs::path folder = workspace / "estimated_masks";
  MaskEstimateOptions estimate;
  estimate.threads = in.threads;
  const fs::path images = staging / undistorted.views.front().image.parent_path();
  const std::optional<EstimatedMasks> made = EstimateObjectMasksWhereCamerasLook(model, images, 2.0, folder, estimate);
  if (!made) {
    summary.masks = kNoObjectToMask;
    return;
  }
  summary.masks = made->Describe();
  for (BundleView& view : undistorted.views) {
    Image mask = ReadMask(RequireMask(folder, view.image.filename().string()));
    if (!view.mask.empty()) {  // the lens's valid area: no photo there
      const Image valid = ReadMask(staging / view.mask);
      for (size_t k = 0; k < mask.data.size() && k < valid.data.size(); ++k) mask.data[k] = std::min(mask.data[k], valid.data[k]);
    }
    view.mask = fs::path("masks") / (view.name + ".png");
    fs::create_directories((staging / view.mask).parent_path());
    WriteImage(staging / view.mask, mask);
  }
  in.masks = folder;
  in.masks_estimated = true;
}

}  // namespace

ImportPszSummary RunImportPsz(const ImportPszOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  ThrowIfMisplaced({{"the output", options.output}, {"--workspace", options.workspace}},
                   {{"the project", options.project}, {"--photos", options.photos}, {"--mesh", options.mesh}});
  const AgisoftProject project = LoadAgisoftProject(options.project, options.chunk);
  { AtomicDirectory probe(options.output, {options.force, {kBundleFileName}}); }  // refuse early
  ImportWorkspace workspace(options.output, options.workspace);
  ImportPszSummary summary;
  summary.layout = project.layout;
  summary.notes = project.notes;
  summary.cameras = static_cast<int>(project.chunk.cameras.size());

  std::vector<DistortedPhoto> photos;
  std::map<int, AgisoftCalibration> calibrations;
  std::map<int, Rigid3> chunk_from_camera;
  std::vector<std::string> missing;
  std::vector<int> camera_of_photo;  // per photo: its camera's id
  size_t turned_back = 0, exif_ignored = 0;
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
    const PhotoOnDisk on_disk = AsAgisoftSawIt(photo, camera, sensor->calibration);
    const AgisoftCalibration calibration = ScaledTo(sensor->calibration, on_disk.width, on_disk.height, photo);
    if (on_disk.turned != 1) ++turned_back;
    if (on_disk.exif_orientation != 1 && on_disk.turned == 1) ++exif_ignored;
    DistortedPhoto p;
    p.turned = on_disk.turned;
    p.name = fs::path(AgisoftStoredFileName(camera.label)).replace_extension().string();
    p.photo = photo;
    p.lens = LensOf(calibration);
    p.lens_key = StrCat(sensor->id, "@", on_disk.width, "x", on_disk.height);
    const Rigid3& pose = *camera.chunk_from_camera;
    p.cam_from_world = {pose.rotation.transpose(), -(pose.rotation.transpose() * pose.translation)};
    calibrations[camera.id] = sensor->calibration;  // the size the tie points were measured at
    chunk_from_camera[camera.id] = pose;
    if (const auto mask = project.masks.find(camera.id); mask != project.masks.end()) {
      p.mask = workspace.Path() / "masks" / (p.name + fs::path(mask->second.member).extension().string());
      fs::create_directories(p.mask.parent_path());
      WriteFileAtomically(p.mask, mask->second.bytes);
    }
    camera_of_photo.push_back(camera.id);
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
  if (turned_back > 0) {
    summary.notes.push_back(StrCat(Plural(turned_back, "photo", "photos"), " turned for display by another program "
                                   "(width and height swapped against the sensor): turned back by the orientation the "
                                   "project records, to the grid Agisoft calibrated"));
  }
  if (exif_ignored > 0) {
    summary.notes.push_back(StrCat(Plural(exif_ignored, "photo", "photos"), " with an EXIF orientation other than 1: "
                                   "used as stored, as Agisoft calibrated them"));
  }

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
    for (size_t i = 0; i < photos.size(); ++i) {
      const int id = camera_of_photo[i];
      photos[i].cam_from_world = project.chunk.WorldFromChunkFor(*project.chunk.FindCamera(id)).CamFromReference(Inverse(chunk_from_camera.at(id)));
    }
  }

  size_t with_masks = 0;
  for (size_t i = 0; i < photos.size(); ++i) with_masks += !photos[i].mask.empty();
  if (with_masks > 0) {
    summary.masks = StrCat(project.masks_source, ": ", with_masks, " of ", photos.size(), " cameras");
  }

  // The photos undistorted into the bundle first: triangulation works on them.
  AtomicDirectory out(options.output, {options.force, {kBundleFileName}});
  UndistortedPhotos undistorted = UndistortPhotos(photos, {options.holdout_every, options.max_size}, out.staging());

  // Proxy: --mesh, else the project's model, else its tie points, else points
  // triangulated from the photos; whatever is passed over is said, with why.
  TriangleMesh mesh;
  std::optional<ProxyAlternative> cut;  // --surface auto, from points: the visibility cut's, to choose from
  const size_t tie_points = project.tie_points.size();
  const auto passed_over = [&](const std::string& what) { summary.proxy_passed_over.push_back(what); };
  const std::string threads = std::to_string(WorkerThreads(options.threads));
  bool triangulate = false;
  std::map<std::string, int> camera_of_view;  // view name -> its camera's id
  for (size_t i = 0; i < photos.size(); ++i) camera_of_view[photos[i].name] = camera_of_photo[i];
  // The proxy route reconstruct takes (pipeline/proxy/sparse_proxy.h), with the project's
  // masks where every blend view has one (undistorted: the bundle's), for the visual hull.
  PointProxyInputs proxy_inputs;
  proxy_inputs.threads = std::stoi(threads);
  proxy_inputs.workspace = workspace.Path();
  proxy_inputs.command = "import-psz";
  proxy_inputs.surface = ParseProxySurface(options.surface);
  const bool every_view_masked =
      !project.masks.empty() && std::all_of(undistorted.views.begin(), undistorted.views.end(), [&](const BundleView& v) {
        return project.masks.count(camera_of_view.at(v.name)) > 0;
      });
  if (every_view_masked) proxy_inputs.masks = out.staging() / "masks";
  if (!options.mesh.empty()) {
    mesh = ReadPly(options.mesh);
    summary.proxy_route = "--mesh " + options.mesh.string();
    if (project.model) passed_over(StrCat("the project's model (", project.model_source, "): --mesh comes first"));
    if (tie_points > 0) passed_over(StrCat("the project's ", tie_points, " tie points: --mesh comes first"));
  } else if (world_frame) {
    // The model and the tie points are in the chunk's frame, the cameras of its
    // components each in their own: only points made in the world frame fit them all.
    if (project.model) passed_over("the project's model: its components have different transforms (world frame)");
    if (tie_points > 0) passed_over("the project's tie points: its components have different transforms (world frame)");
    triangulate = true;
  } else if (project.model) {
    const SimplifiedMesh simplified =
        SimplifyMesh(*project.model, options.max_faces > 0 ? options.max_faces : project.model->faces.size());
    mesh = simplified.mesh;
    summary.proxy_route = StrCat("the project's model (", project.model_source, ", ",
                                 Plural(simplified.faces_before, "face", "faces"));
    if (simplified.simplified) {
      const double radius = 0.5 * (BoundingBox(mesh).max - BoundingBox(mesh).min).norm();
      const ChamferDistance d = MeasureChamfer(mesh, *project.model, 20000);
      summary.proxy_route += StrCat(", simplified to ", mesh.faces.size(), " (--max-faces ", options.max_faces,
                                    "): error at most ", Fixed(100.0 * simplified.error / radius, 3),
                                    "% of its radius, mean distance ", Fixed(100.0 * d.Symmetric() / radius, 4),
                                    "%");
    }
    summary.proxy_route += ")";
    if (tie_points > 0) passed_over(StrCat("the project's ", tie_points, " tie points: its model comes first"));
  } else {
    const ColmapModel tie_model = TiePointModel(project, calibrations, chunk_from_camera, undistorted.views, camera_of_view);
    const size_t reliable = ReliablePoints(tie_model, 2.0).size();
    if (reliable >= 100) {
      PointProxyInputs in = proxy_inputs;
      in.model = &tie_model;
      if (project.masks.empty() && options.estimate_masks == "always") {
        EstimateMasks(tie_model, out.staging(), workspace.Path(), undistorted, in, summary);
      }
      PointProxy proxy = MeshProxyFromPoints(FindColmap(), in);
      mesh = std::move(proxy.mesh);
      const std::string from = StrCat("the project's tie points (", project.tie_points_source, ": ", tie_points, ") as ");
      summary.proxy_route = from + proxy.route;
      if (proxy.cut) cut = ProxyAlternative{"visibility", std::move(*proxy.cut), from + proxy.cut_route};
    } else {
      passed_over(tie_points == 0 ? "no model and no tie points in the project"
                                  : StrCat("no model; the project's ", tie_points, " tie points: ", reliable,
                                           " seen by 3 cameras within 2 px, too few"));
      triangulate = true;
    }
  }
  if (triangulate) {
    const ColmapInstallation colmap = FindColmap();
    KnownPoseOptions known;
    known.threads = threads;
    const ColmapModel triangulated =
        TriangulateWithKnownPoses(colmap, undistorted.views, out.staging(), workspace.Path() / "triangulation", known);
    PointProxyInputs in = proxy_inputs;
    in.model = &triangulated;
    if (project.masks.empty() && options.estimate_masks != "never") {
      EstimateMasks(triangulated, out.staging(), workspace.Path(), undistorted, in, summary);
    }
    PointProxy proxy;
    try {
      proxy = MeshProxyFromPoints(colmap, in);
    } catch (const Error& e) {
      ThrowIn(options.project, StrCat("has no model or tie points to make a proxy from, and triangulating its photos "
                                      "did not give enough (", e.what(), "); pass --mesh FILE (chunk coordinates)"));
    }
    mesh = std::move(proxy.mesh);
    const std::string from = StrCat("triangulated from the photos with the cameras held fixed (",
                                    DescribeTriangulation(triangulated), ") as ");
    summary.proxy_route = from + proxy.route;
    if (proxy.cut) cut = ProxyAlternative{"visibility", std::move(*proxy.cut), from + proxy.cut_route};
  }

  nlohmann::json world = nullptr;
  if (project.chunk.world_from_chunk) {
    const Similarity3& s = *project.chunk.world_from_chunk;
    world = {{"rotation", {s.rotation(0, 0), s.rotation(0, 1), s.rotation(0, 2), s.rotation(1, 0), s.rotation(1, 1),
                           s.rotation(1, 2), s.rotation(2, 0), s.rotation(2, 1), s.rotation(2, 2)}},
             {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}},
             {"scale", s.scale}};
  }
  const Provenance provenance = CommandProvenance("ulr import-psz", {options.project.string()},
                                                  nlohmann::json{{"layout", project.layout},
                                                                 {"chunk", project.chunk.id},
                                                                 {"frame", world_frame ? "world" : "chunk"},
                                                                 {"proxy", summary.proxy_route},
                                                                 // world = scale * rotation * chunk + translation; the
                                                                 // bundle's frame is the chunk's (plus its origin)
                                                                 {"world_from_chunk", world},
                                                                 {"not_aligned", summary.not_aligned},
                                                                 {"disabled", summary.disabled},
                                                                 {"missing_photos", summary.missing_photos.size()}}.dump());
  const Bundle bundle = FinishBundle(undistorted, mesh, out.staging(), provenance);
  if (cut) {
    summary.surface_choice = KeepTheProxyThePhotosPrefer(out.staging(), "poisson", std::move(*cut), summary.proxy_route);
  }
  out.Commit();
  summary.output = out.destination();
  summary.imported = static_cast<int>(bundle.views.size() + bundle.heldout_views.size());
  summary.heldout = static_cast<int>(bundle.heldout_views.size());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ulr
