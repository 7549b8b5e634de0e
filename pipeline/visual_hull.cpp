#include "pipeline/visual_hull.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "io/camera_model.h"
#include "io/error.h"
#include "io/image.h"
#include "pipeline/import_colmap.h"
#include "pipeline/progress.h"

namespace ulr {

bool VoxelGrid::Near(const Eigen::Vector3d& p, int dilation) const {
  const Eigen::Vector3d q = (p - origin) / voxel_size;
  const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y())),
            cz = static_cast<int>(std::floor(q.z()));
  for (int z = cz - dilation; z <= cz + dilation; ++z)
    for (int y = cy - dilation; y <= cy + dilation; ++y)
      for (int x = cx - dilation; x <= cx + dilation; ++x)
        if (Occupied(x, y, z)) return true;
  return false;
}

size_t VoxelGrid::OccupiedCount() const { return static_cast<size_t>(std::count(occupied.begin(), occupied.end(), 1)); }

VoxelGrid CarveVisualHull(const ColmapModel& model, const std::filesystem::path& masks, const Aabb& box,
                          int resolution, int threads) {
  if (resolution < 2) throw Error("visual hull: resolution must be >= 2");
  VoxelGrid grid;
  const Eigen::Vector3d extent = box.max - box.min;
  grid.voxel_size = extent.maxCoeff() / resolution;
  if (!(grid.voxel_size > 0)) throw Error("visual hull: empty bounding box");
  grid.origin = box.min;
  for (int a = 0; a < 3; ++a) grid.size(a) = std::max(1, static_cast<int>(std::ceil(extent(a) / grid.voxel_size)));
  const size_t count = static_cast<size_t>(grid.size.prod());
  grid.occupied.assign(count, 1);
  std::vector<uint16_t> seen(count, 0);  // photos whose frame each voxel falls in

  Progress progress("visual hull (photos carved)", model.images.size());
  for (const auto& [id, image] : model.images) {
    const std::filesystem::path file = RequireMask(masks, image.name);
    const Image mask = ReadImage(file);
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    if (mask.width != camera.width || mask.height != camera.height) {
      ThrowIn(file, StrCat("mask is ", mask.width, "x", mask.height, ", its photo ", camera.width, "x", camera.height));
    }
    const Rigid3 cam_from_world = image.CamFromWorld();
    // Each thread carves its own z-slabs: no voxel is touched by two threads.
    const auto carve_slabs = [&](int first_z, int step) {
      for (int z = first_z; z < grid.size.z(); z += step)
        for (int y = 0; y < grid.size.y(); ++y)
          for (int x = 0; x < grid.size.x(); ++x) {
            const size_t i = grid.Index(x, y, z);
            if (!grid.occupied[i]) continue;
            const Eigen::Vector3d p = cam_from_world * grid.Center(x, y, z);
            if (!(p.z() > 0)) continue;
            const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
            if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < camera.width && pixel.y() < camera.height)) continue;
            ++seen[i];
            if (mask.at(static_cast<int>(pixel.x()), static_cast<int>(pixel.y()), 0) <= 0.5f) grid.occupied[i] = 0;
          }
    };
    std::vector<std::thread> workers;
    const int n = std::max(1, threads);
    for (int t = 1; t < n; ++t) workers.emplace_back(carve_slabs, t, n);
    carve_slabs(0, n);
    for (std::thread& w : workers) w.join();
    progress.Advance();
  }
  for (size_t i = 0; i < count; ++i) {
    if (seen[i] < 3) grid.occupied[i] = 0;
  }
  return grid;
}

TriangleMesh HullSurfaceSamples(const VoxelGrid& grid) {
  static const int kNeighbours[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  TriangleMesh samples;
  for (int z = 0; z < grid.size.z(); ++z)
    for (int y = 0; y < grid.size.y(); ++y)
      for (int x = 0; x < grid.size.x(); ++x) {
        if (!grid.Occupied(x, y, z)) continue;
        Eigen::Vector3d outward = Eigen::Vector3d::Zero();
        for (const auto& d : kNeighbours) {
          if (!grid.Occupied(x + d[0], y + d[1], z + d[2])) outward += Eigen::Vector3d(d[0], d[1], d[2]);
        }
        if (outward.squaredNorm() == 0) continue;  // interior, or a one-voxel sliver
        samples.vertices.push_back(grid.Center(x, y, z));
        samples.normals.push_back(outward.normalized());
        samples.colors.push_back({128, 128, 128});
      }
  return samples;
}

}  // namespace ulr
