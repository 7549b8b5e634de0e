#include "pipeline/import/photo_bundle.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "io/core/error.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "pipeline/progress.h"

namespace ulr {
namespace fs = std::filesystem;

UndistortedPhotos UndistortPhotos(const std::vector<DistortedPhoto>& photos, const PhotoBundleOptions& options,
                                  const fs::path& directory) {
  if (photos.empty()) throw Error("no registered photos to make a bundle of");
  UndistortedPhotos out;
  // A photographer holds the camera upright on average: the scene's up is the mean of
  // the cameras' up directions (-y in the camera frame).
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  for (const DistortedPhoto& p : photos) up -= p.cam_from_world.rotation.row(1).transpose();
  out.up = up.norm() > 1e-9 ? up.normalized() : Eigen::Vector3d::UnitZ();

  fs::create_directories(directory / "images");
  fs::create_directories(directory / "masks");
  std::map<std::string, std::unique_ptr<Undistorter>> undistorters;  // one per lens
  Progress progress("bundle: undistorting photos", photos.size());
  size_t index = 0;
  for (const DistortedPhoto& p : photos) {
    const PinholeCamera pinhole = UndistortedCamera(p.lens, options.max_size);
    std::unique_ptr<Undistorter>& undistorter = undistorters[p.lens_key];
    if (!undistorter) undistorter = std::make_unique<Undistorter>(p.lens, pinhole);
    if (!fs::exists(p.photo)) ThrowIn(p.photo, "photo is missing");
    const Image photo = p.turned == 1 ? ReadImage(p.photo) : StoredFromDisplayed(ReadImage(p.photo), p.turned);
    if (photo.width != p.lens.ideal.width || photo.height != p.lens.ideal.height) {
      ThrowIn(p.photo, StrCat("is ", photo.width, "x", photo.height, " but its camera is ", p.lens.ideal.width, "x",
                              p.lens.ideal.height));
    }
    BundleView view;
    view.name = p.name;
    view.image = fs::path("images") / (p.name + ".png");
    view.camera = pinhole;
    view.cam_from_local = p.cam_from_world;
    WriteImage(directory / view.image, undistorter->UndistortPhoto(photo));

    // Masks: the user's, through the same maps; else only the lens's valid region,
    // so black borders of a strong lens never blend in.
    const bool lens_clips = std::any_of(undistorter->valid().data.begin(), undistorter->valid().data.end(),
                                        [](float v) { return v == 0.0f; });
    if (!p.mask.empty() || lens_clips) {
      view.mask = fs::path("masks") / (p.name + ".png");
      Image mask = undistorter->valid();
      if (!p.mask.empty()) {
        const Image drawn = ReadMask(p.mask);  // its errors name the file already
        try {
          mask = undistorter->UndistortMask(drawn);
        } catch (const Error& e) {
          ThrowIn(p.mask, e.what());  // which mask, as the user named it
        }
      }
      WriteImage(directory / view.mask, mask);
    }
    const bool heldout = options.holdout_every >= 2 &&
                         index % static_cast<size_t>(options.holdout_every) ==
                             static_cast<size_t>(options.holdout_every - 1);
    (heldout ? out.heldout : out.views).push_back(view);
    ++index;
    progress.Advance();
  }
  return out;
}

Bundle FinishBundle(const UndistortedPhotos& photos, const TriangleMesh& mesh, const fs::path& directory,
                    const Provenance& provenance) {
  if (mesh.faces.empty()) throw Error("the proxy mesh has no faces");
  // Everything re-centred on the mesh, in double, before anything becomes float.
  const Aabb box = BoundingBox(mesh);
  const Eigen::Vector3d origin = 0.5 * (box.min + box.max);
  Bundle bundle;
  bundle.origin = origin;
  bundle.mesh = mesh;
  for (Eigen::Vector3d& v : bundle.mesh.vertices) v -= origin;
  bundle.scene.center = Eigen::Vector3d::Zero();
  bundle.scene.radius = 0.0;
  for (const Eigen::Vector3d& v : bundle.mesh.vertices) bundle.scene.radius = std::max(bundle.scene.radius, v.norm());
  bundle.scene.up = photos.up;
  bundle.provenance = provenance;
  const auto recentred = [&](std::vector<BundleView> views) {
    for (BundleView& v : views) v.cam_from_local = CamFromLocal(v.cam_from_local, origin);
    return views;
  };
  bundle.views = recentred(photos.views);
  bundle.heldout_views = recentred(photos.heldout);
  WriteBundle(bundle, directory);
  return bundle;
}

Bundle WriteBundleFromPhotos(const std::vector<DistortedPhoto>& photos, const TriangleMesh& mesh,
                             const PhotoBundleOptions& options, const fs::path& directory,
                             const Provenance& provenance) {
  if (mesh.faces.empty()) throw Error("the proxy mesh has no faces");
  return FinishBundle(UndistortPhotos(photos, options, directory), mesh, directory, provenance);
}

Bundle WriteBundleFromColmap(const ColmapBundleInputs& in, const fs::path& directory,
                             const Provenance& provenance) {
  const ColmapModel& model = *in.model;
  if (model.images.empty()) throw Error("the COLMAP model has no registered images");
  std::vector<DistortedPhoto> photos;
  for (const auto& [id, image] : model.images) {
    DistortedPhoto p;
    // COLMAP names are unique paths below the image folder: flatten them.
    p.name = fs::path(image.name).replace_extension().generic_string();
    std::replace(p.name.begin(), p.name.end(), '/', '_');
    p.photo = in.images / image.name;
    p.lens = LensOf(model.cameras.at(image.camera_id).intrinsics);
    p.lens_key = std::to_string(image.camera_id);
    p.cam_from_world = image.CamFromWorld();
    if (!in.masks.empty()) p.mask = RequireMask(in.masks, image.name);
    photos.push_back(std::move(p));
  }
  return WriteBundleFromPhotos(photos, in.mesh, {in.holdout_every, in.max_size}, directory, provenance);
}

}  // namespace ulr
