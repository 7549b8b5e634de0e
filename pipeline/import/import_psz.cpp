#include "pipeline/import/import_psz.h"

#include <sstream>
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
#include "pipeline/colmap/known_pose_points.h"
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
  appearance.Check();
}

const char* MaskEstimationName(MaskEstimation when) {
  switch (when) {
    case MaskEstimation::kAlways: return "always";
    case MaskEstimation::kNever: return "never";
    case MaskEstimation::kAuto: break;
  }
  return "auto";
}

MaskEstimation ParseMaskEstimation(const std::string& name) {
  for (const MaskEstimation when : {MaskEstimation::kAuto, MaskEstimation::kAlways, MaskEstimation::kNever}) {
    if (name == MaskEstimationName(when)) return when;
  }
  throw Error(StrCat("--estimate-masks: '", name, "' (choose auto, always or never)"));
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

namespace {

// The project's enabled, aligned cameras with photos, as the undistortion takes them,
// and what the tie points and the frame need of each.
struct CollectedPhotos {
  std::vector<DistortedPhoto> photos;
  std::vector<int> camera_of_photo;                  // per photo: its camera's id
  std::map<int, AgisoftCalibration> calibrations;    // by camera id: at the size the tie points were measured at
  std::map<int, Rigid3> chunk_from_camera;           // by camera id
  std::map<std::string, int> CameraOfView() const {  // view name -> its camera's id
    std::map<std::string, int> out;
    for (size_t i = 0; i < photos.size(); ++i) out[photos[i].name] = camera_of_photo[i];
    return out;
  }
};

// One camera's photo as the undistortion takes it, its mask (from masks.zip) written into
// the workspace.
DistortedPhoto PhotoOf(const AgisoftProject& project, size_t i, const AgisoftSensor& sensor, const fs::path& photo,
                       const PhotoOnDisk& on_disk, const fs::path& workspace) {
  const AgisoftCamera& camera = project.chunk.cameras[i];
  DistortedPhoto p;
  p.turned = on_disk.turned;
  p.name = fs::path(AgisoftStoredFileName(camera.label)).replace_extension().string();
  p.photo = photo;
  p.lens = LensOf(ScaledTo(sensor.calibration, on_disk.width, on_disk.height, photo));
  p.lens_key = StrCat(sensor.id, "@", on_disk.width, "x", on_disk.height);
  const Rigid3& pose = *camera.chunk_from_camera;
  p.cam_from_world = {pose.rotation.transpose(), -(pose.rotation.transpose() * pose.translation)};
  if (const auto mask = project.masks.find(camera.id); mask != project.masks.end()) {
    p.mask = workspace / "masks" / (p.name + fs::path(mask->second.member).extension().string());
    fs::create_directories(p.mask.parent_path());
    WriteFileAtomically(p.mask, mask->second.bytes);
  }
  return p;
}

// The sensor of a camera to import, refused unless it is a calibrated frame camera.
const AgisoftSensor& FrameSensorOf(const AgisoftProject& project, const AgisoftCamera& camera, const fs::path& file) {
  const AgisoftSensor* sensor = project.chunk.FindSensor(camera.sensor_id);
  if (!sensor) ThrowIn(file, StrCat("camera '", camera.label, "' names sensor ", camera.sensor_id, ", which does not exist"));
  if (sensor->type != "frame") {
    ThrowIn(file, StrCat("sensor '", sensor->label, "' is of type '", sensor->type,
                         "': not supported (only frame cameras; no fisheye or spherical)"));
  }
  if (!sensor->has_calibration) ThrowIn(file, StrCat("sensor '", sensor->label, "' has no calibration"));
  return *sensor;
}

// Missing photos are an error naming them, unless --allow-missing-photos and some are found.
void CheckMissingPhotos(const std::vector<std::string>& missing, size_t found, const ImportPszOptions& options) {
  if (missing.empty() || (options.allow_missing_photos && found > 0)) return;
  std::string list;
  for (size_t i = 0; i < missing.size() && i < 8; ++i) list += "\n  " + missing[i];
  if (missing.size() > 8) list += StrCat("\n  ... and ", missing.size() - 8, " more");
  ThrowIn(options.project, StrCat(missing.size(), " of ", missing.size() + found,
                                  " aligned cameras have no photo (looked at the stored paths, beside the "
                                  "project and in --photos):", list,
                                  found == 0 ? "" : "\npass --photos DIR, or --allow-missing-photos to import the rest"));
}

CollectedPhotos CollectPhotos(const AgisoftProject& project, const ImportPszOptions& options, const fs::path& workspace,
                              ImportPszSummary& summary) {
  CollectedPhotos out;
  size_t turned_back = 0, exif_ignored = 0;
  for (size_t i = 0; i < project.chunk.cameras.size(); ++i) {
    const AgisoftCamera& camera = project.chunk.cameras[i];
    if (!camera.enabled || !camera.chunk_from_camera) {
      ++(camera.enabled ? summary.not_aligned : summary.disabled);
      continue;
    }
    const AgisoftSensor& sensor = FrameSensorOf(project, camera, options.project);
    const fs::path photo = FindPhoto(camera, project.photo_bases[i], options.project.parent_path(), options.photos);
    if (photo.empty()) {
      summary.missing_photos.push_back(camera.photo_path.empty() ? camera.label : camera.photo_path);
      continue;
    }
    const PhotoOnDisk on_disk = AsAgisoftSawIt(photo, camera, sensor.calibration);
    turned_back += on_disk.turned != 1;
    exif_ignored += on_disk.exif_orientation != 1 && on_disk.turned == 1;
    out.photos.push_back(PhotoOf(project, i, sensor, photo, on_disk, workspace));
    out.camera_of_photo.push_back(camera.id);
    out.calibrations[camera.id] = sensor.calibration;
    out.chunk_from_camera[camera.id] = *camera.chunk_from_camera;
  }
  CheckMissingPhotos(summary.missing_photos, out.photos.size(), options);
  if (out.photos.empty()) ThrowIn(options.project, "has no aligned, enabled camera to import");
  if (turned_back > 0) {
    summary.notes.push_back(StrCat(Plural(turned_back, "photo", "photos"), " turned for display by another program "
                                   "(width and height swapped against the sensor): turned back by the orientation the "
                                   "project records, to the grid Agisoft calibrated"));
  }
  if (exif_ignored > 0) {
    summary.notes.push_back(StrCat(Plural(exif_ignored, "photo", "photos"), " with an EXIF orientation other than 1: "
                                   "used as stored, as Agisoft calibrated them"));
  }
  size_t with_masks = 0;
  for (const DistortedPhoto& p : out.photos) with_masks += !p.mask.empty();
  if (with_masks > 0) summary.masks = StrCat(project.masks_source, ": ", with_masks, " of ", out.photos.size(), " cameras");
  return out;
}

// Cameras of components with different transforms live in different internal frames:
// then every pose goes to world coordinates (re-centred in double when packed). True
// when it did.
bool MoveToWorldFrameIfComponentsDiffer(const AgisoftProject& project, CollectedPhotos& collected) {
  bool differ = false;
  std::optional<Similarity3> first;
  for (const AgisoftCamera& camera : project.chunk.cameras) {
    if (!collected.chunk_from_camera.count(camera.id)) continue;
    const Similarity3 s = project.chunk.WorldFromChunkFor(camera);
    if (!first) first = s;
    differ = differ || s != *first;
  }
  if (!differ) return false;
  for (size_t i = 0; i < collected.photos.size(); ++i) {
    const int id = collected.camera_of_photo[i];
    collected.photos[i].cam_from_world = project.chunk.WorldFromChunkFor(*project.chunk.FindCamera(id))
                                             .CamFromReference(Inverse(collected.chunk_from_camera.at(id)));
  }
  return true;
}

// What the proxy choice works from: the project, its photos undistorted into the
// bundle's staging, the workspace.
struct ProxyChoiceInputs {
  const ImportPszOptions& options;
  const AgisoftProject& project;
  const CollectedPhotos& collected;
  bool world_frame = false;
  UndistortedPhotos& undistorted;  // estimated masks go into its views
  fs::path staging;
  fs::path workspace;
  PointProxyInputs points;         // reconstruct's route from points, with the project's masks where every view has one
};

struct ChosenProxy {
  TriangleMesh mesh;
  std::string route;                    // what the proxy was made from
  std::vector<std::string> passed_over; // the project's other sources, and why not used
  std::optional<ProxyAlternative> cut;  // --surface auto, from points: the visibility cut's, to choose from
};

// The project's model, simplified to --max-faces, with the error that made.
ChosenProxy ProxyFromModel(const ProxyChoiceInputs& in) {
  const AgisoftProject& project = in.project;
  const auto max_faces = in.options.max_faces;
  const SimplifiedMesh simplified = SimplifyMesh(*project.model, max_faces > 0 ? max_faces : project.model->faces.size());
  ChosenProxy out{simplified.mesh, StrCat("the project's model (", project.model_source, ", ",
                                          Plural(simplified.faces_before, "face", "faces")), {}, std::nullopt};
  if (simplified.simplified) {
    const double radius = 0.5 * (BoundingBox(out.mesh).max - BoundingBox(out.mesh).min).norm();
    const ChamferDistance d = MeasureChamfer(out.mesh, *project.model, 20000);
    out.route += StrCat(", simplified to ", out.mesh.faces.size(), " (--max-faces ", max_faces, "): error at most ",
                        Fixed(100.0 * simplified.error / radius, 3), "% of its radius, mean distance ",
                        Fixed(100.0 * d.Symmetric() / radius, 4), "%");
  }
  out.route += ")";
  return out;
}

// Points meshed by reconstruct's route; `from` says where the points came from.
ChosenProxy ProxyFromPoints(const ProxyChoiceInputs& in, const ColmapModel& model, bool estimate_masks,
                            const std::string& from, ImportPszSummary& summary) {
  PointProxyInputs points = in.points;
  points.model = &model;
  if (in.project.masks.empty() && estimate_masks) {
    EstimateMasks(model, in.staging, in.workspace, in.undistorted, points, summary);
  }
  PointProxy proxy = MeshProxyFromPoints(FindColmap(), points);
  ChosenProxy out{std::move(proxy.mesh), from + proxy.route, {}, std::nullopt};
  if (proxy.cut) out.cut = ProxyAlternative{"visibility", std::move(*proxy.cut), from + proxy.cut_route};
  return out;
}

// Points triangulated from the undistorted photos with the imported cameras held fixed.
ChosenProxy ProxyFromTriangulation(const ProxyChoiceInputs& in, ImportPszSummary& summary) {
  KnownPoseOptions known;
  known.threads = in.points.threads;
  const ColmapModel triangulated =
      TriangulateWithKnownPoses(FindColmap(), in.undistorted.views, in.staging, in.workspace / "triangulation", known);
  const std::string from =
      StrCat("triangulated from the photos with the cameras held fixed (", DescribeTriangulation(triangulated), ") as ");
  try {
    return ProxyFromPoints(in, triangulated, in.options.estimate_masks != MaskEstimation::kNever, from, summary);
  } catch (const Error& e) {
    ThrowIn(in.options.project, StrCat("has no model or tie points to make a proxy from, and triangulating its photos "
                                       "did not give enough (", e.what(), "); pass --mesh FILE (chunk coordinates)"));
  }
}

// The proxy, in this order: --mesh, the project's model, its tie points (where 100 are
// reliable), else points triangulated from the photos; whatever is passed over is said,
// with why.
ChosenProxy ChooseProxy(const ProxyChoiceInputs& in, ImportPszSummary& summary) {
  const AgisoftProject& project = in.project;
  const size_t tie_points = project.tie_points.size();
  std::vector<std::string> passed_over;
  const auto with = [&](ChosenProxy chosen) {
    chosen.passed_over.insert(chosen.passed_over.begin(), passed_over.begin(), passed_over.end());
    return chosen;
  };
  if (!in.options.mesh.empty()) {
    if (project.model) passed_over.push_back(StrCat("the project's model (", project.model_source, "): --mesh comes first"));
    if (tie_points > 0) passed_over.push_back(StrCat("the project's ", tie_points, " tie points: --mesh comes first"));
    return with({ReadPly(in.options.mesh), "--mesh " + in.options.mesh.string(), {}, std::nullopt});
  }
  if (in.world_frame) {
    // The model and the tie points are in the chunk's frame, the cameras of its
    // components each in their own: only points made in the world frame fit them all.
    if (project.model) passed_over.push_back("the project's model: its components have different transforms (world frame)");
    if (tie_points > 0) passed_over.push_back("the project's tie points: its components have different transforms (world frame)");
    return with(ProxyFromTriangulation(in, summary));
  }
  if (project.model) {
    if (tie_points > 0) passed_over.push_back(StrCat("the project's ", tie_points, " tie points: its model comes first"));
    return with(ProxyFromModel(in));
  }
  const ColmapModel tie_model = TiePointModel(project, in.collected.calibrations, in.collected.chunk_from_camera,
                                              in.undistorted.views, in.collected.CameraOfView());
  const size_t reliable = ReliablePoints(tie_model, 2.0).size();
  if (reliable >= 100) {
    return with(ProxyFromPoints(in, tie_model, in.options.estimate_masks == MaskEstimation::kAlways,
                                StrCat("the project's tie points (", project.tie_points_source, ": ", tie_points, ") as "),
                                summary));
  }
  passed_over.push_back(tie_points == 0 ? "no model and no tie points in the project"
                                        : StrCat("no model; the project's ", tie_points, " tie points: ", reliable,
                                                 " seen by 3 cameras within 2 px, too few"));
  return with(ProxyFromTriangulation(in, summary));
}

// reconstruct's route from points for this import: the project's masks (undistorted: the
// bundle's) where every blend view has one, for the visual hull.
PointProxyInputs PointRouteOf(const ImportPszOptions& options, const AgisoftProject& project,
                              const CollectedPhotos& collected, const UndistortedPhotos& undistorted,
                              const fs::path& staging, const fs::path& workspace) {
  PointProxyInputs in;
  in.threads = WorkerThreads(options.threads);
  in.workspace = workspace;
  in.command = "import-psz";
  in.surface = options.surface;
  const std::map<std::string, int> camera_of_view = collected.CameraOfView();
  const bool every_view_masked =
      !project.masks.empty() && std::all_of(undistorted.views.begin(), undistorted.views.end(), [&](const BundleView& v) {
        return project.masks.count(camera_of_view.at(v.name)) > 0;
      });
  if (every_view_masked) in.masks = staging / "masks";
  return in;
}

// world = scale * rotation * chunk + translation; the bundle's frame is the chunk's (plus
// its origin). Null without a chunk transform.
nlohmann::json WorldFromChunkJson(const AgisoftChunk& chunk) {
  if (!chunk.world_from_chunk) return nullptr;
  const Similarity3& s = *chunk.world_from_chunk;
  return {{"rotation", {s.rotation(0, 0), s.rotation(0, 1), s.rotation(0, 2), s.rotation(1, 0), s.rotation(1, 1),
                        s.rotation(1, 2), s.rotation(2, 0), s.rotation(2, 1), s.rotation(2, 2)}},
          {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}},
          {"scale", s.scale}};
}

Provenance ImportProvenance(const ImportPszOptions& options, const AgisoftProject& project, bool world_frame,
                            const ImportPszSummary& summary) {
  return CommandProvenance("ulr import-psz", {options.project.string()},
                           nlohmann::json{{"layout", project.layout},
                                          {"chunk", project.chunk.id},
                                          {"frame", world_frame ? "world" : "chunk"},
                                          {"proxy", summary.proxy_route},
                                          {"world_from_chunk", WorldFromChunkJson(project.chunk)},
                                          {"not_aligned", summary.not_aligned},
                                          {"disabled", summary.disabled},
                                          {"missing_photos", summary.missing_photos.size()}}
                               .dump());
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
  CollectedPhotos collected = CollectPhotos(project, options, workspace.Path(), summary);
  const bool world_frame = MoveToWorldFrameIfComponentsDiffer(project, collected);

  // The photos undistorted into the bundle first: triangulation works on them.
  AtomicDirectory out(options.output, {options.force, {kBundleFileName}});
  UndistortedPhotos undistorted = UndistortPhotos(collected.photos, {options.holdout_every, options.max_size}, out.staging());
  const ProxyChoiceInputs in{options, project, collected, world_frame, undistorted, out.staging(), workspace.Path(),
                             PointRouteOf(options, project, collected, undistorted, out.staging(), workspace.Path())};
  ChosenProxy proxy = ChooseProxy(in, summary);
  summary.proxy_route = proxy.route;
  summary.proxy_passed_over = proxy.passed_over;

  const Bundle bundle = FinishBundle(undistorted, proxy.mesh, out.staging(),
                                     ImportProvenance(options, project, world_frame, summary));
  if (proxy.cut) {
    summary.surface_choice = KeepTheProxyThePhotosPrefer(out.staging(), "poisson", std::move(*proxy.cut), summary.proxy_route);
  }
  summary.appearance = AdjustBundleAppearance(out.staging(), options.appearance).result.Describe();
  out.Commit();
  summary.output = out.destination();
  summary.imported = static_cast<int>(bundle.views.size() + bundle.heldout_views.size());
  summary.heldout = static_cast<int>(bundle.heldout_views.size());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

std::string FormatImportPszSummary(const ImportPszSummary& s) {
  std::ostringstream out;
  out << "wrote " << s.output.string() << " from a " << s.layout << ": " << s.imported << " of " << s.cameras
      << " cameras (" << s.heldout << " held out; skipped " << s.not_aligned << " not aligned, " << s.disabled
      << " disabled, " << s.missing_photos.size() << " without photos) in " << s.seconds << " s; proxy: "
      << s.proxy_route << "\n";
  for (const std::string& p : s.proxy_passed_over) out << "  not used: " << p << "\n";
  if (!s.surface_choice.empty()) out << "  surface: " << s.surface_choice << "\n";
  if (!s.masks.empty()) out << "  masks: " << s.masks << "\n";
  if (!s.appearance.empty()) out << "  appearance: " << s.appearance << "\n";
  for (const std::string& n : s.notes) out << "  note: " << n << "\n";
  return out.str();
}

}  // namespace ulr
