#include "pipeline/reconstruct/visual_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "io/core/error.h"
#include "io/geometry/camera_model.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "pipeline/progress.h"

namespace ulr {

namespace {

// The photo's mask, checked to be the photo's size.
Image ReadMaskOf(const std::filesystem::path& masks, const ColmapImage& image, const CameraIntrinsics& camera) {
  const std::filesystem::path file = RequireMask(masks, image.name);
  Image mask = ReadMask(file);
  if (mask.width != camera.width || mask.height != camera.height) {
    ThrowIn(file, StrCat("mask is ", mask.width, "x", mask.height, ", its photo ", camera.width, "x", camera.height));
  }
  return mask;
}

// Runs body(i) for i in [0, count) on `threads` threads, each taking every n-th index:
// no index is touched by two threads.
template <typename Body>
void ParallelFor(size_t count, int threads, const Body& body) {
  const size_t n = static_cast<size_t>(std::max(1, threads));
  const auto stride = [&](size_t first) {
    for (size_t i = first; i < count; i += n) body(i);
  };
  std::vector<std::thread> workers;
  for (size_t t = 1; t < n; ++t) workers.emplace_back(stride, t);
  stride(0);
  for (std::thread& w : workers) w.join();
}

// Signed distance to the mask's outline in pixels, positive inside, per pixel centre:
// the outline lies halfway between an object pixel and a background one, so a pixel
// next to it is 0.5 in or out.
cv::Mat SignedOutlineDistance(const Image& mask) {
  cv::Mat inside(mask.height, mask.width, CV_8U);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) inside.at<uint8_t>(y, x) = mask.at(x, y, 0) > 0.5f ? 255 : 0;
  cv::Mat outside = 255 - inside;
  cv::Mat to_outside, to_inside;
  cv::distanceTransform(inside, to_outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);  // 0 on background pixels
  cv::distanceTransform(outside, to_inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);  // 0 on object pixels
  cv::Mat signed_distance(mask.height, mask.width, CV_32F);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      signed_distance.at<float>(y, x) = inside.at<uint8_t>(y, x) ? to_outside.at<float>(y, x) - 0.5f
                                                                  : 0.5f - to_inside.at<float>(y, x);
    }
  return signed_distance;
}

// Bilinear between pixel centres, clamped at the border.
double Bilinear(const cv::Mat& field, const Eigen::Vector2d& pixel) {
  const double fx = std::clamp(pixel.x() - 0.5, 0.0, field.cols - 1.0), fy = std::clamp(pixel.y() - 0.5, 0.0, field.rows - 1.0);
  const int x0 = std::min(static_cast<int>(fx), std::max(0, field.cols - 2)), y0 = std::min(static_cast<int>(fy), std::max(0, field.rows - 2));
  const int x1 = std::min(x0 + 1, field.cols - 1), y1 = std::min(y0 + 1, field.rows - 1);
  const double ax = fx - x0, ay = fy - y0;
  const double top = (1 - ax) * field.at<float>(y0, x0) + ax * field.at<float>(y0, x1);
  const double bottom = (1 - ax) * field.at<float>(y1, x0) + ax * field.at<float>(y1, x1);
  return (1 - ay) * top + ay * bottom;
}

struct Sighting {
  Eigen::Vector2d pixel;
  double depth;
};

// Half the spacing of the points one photo sees (their bounding box shared among them),
// 2 to 20 px: a sample that near a point's projection is on its line of sight.
double SightingRadius(const std::vector<Sighting>& sightings) {
  Eigen::Vector2d lo = sightings.front().pixel, hi = lo;
  for (const Sighting& s : sightings) {
    lo = lo.cwiseMin(s.pixel);
    hi = hi.cwiseMax(s.pixel);
  }
  const double area = (hi - lo).prod();
  return std::clamp(0.5 * std::sqrt(area / static_cast<double>(sightings.size())), 2.0, 20.0);
}

}  // namespace

VoxelGrid CarveVisualHull(const ColmapModel& model, const std::filesystem::path& masks, const Aabb& box,
                          int resolution, int threads) {
  if (resolution < 2) throw Error("visual hull: resolution must be >= 2");
  const double voxel_size = (box.max - box.min).maxCoeff() / resolution;
  if (!(voxel_size > 0)) throw Error("visual hull: empty bounding box");
  VoxelGrid grid;
  static_cast<CellLattice&>(grid) = CellLattice::Covering(box, voxel_size);
  const size_t count = grid.CellCount();
  grid.occupied.assign(count, 1);
  std::vector<uint16_t> seen(count, 0);  // photos whose frame each voxel falls in

  Progress progress("visual hull (photos carved)", model.images.size());
  for (const auto& [id, image] : model.images) {
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const Image mask = ReadMaskOf(masks, image, camera);
    const Rigid3 cam_from_world = image.CamFromWorld();
    // Each thread carves its own z-slabs: no voxel is touched by two threads.
    ParallelFor(static_cast<size_t>(grid.size.z()), threads, [&](size_t slab) {
      const int z = static_cast<int>(slab);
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
    });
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

std::vector<double> SilhouetteDistance(const std::vector<Eigen::Vector3d>& points, const ColmapModel& model,
                                       const std::filesystem::path& masks, int threads) {
  std::vector<double> distance(points.size(), std::numeric_limits<double>::infinity());
  Progress progress("visual hull (outlines)", model.images.size());
  for (const auto& [id, image] : model.images) {
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const cv::Mat outline = SignedOutlineDistance(ReadMaskOf(masks, image, camera));
    const Rigid3 cam_from_world = image.CamFromWorld();
    // A pixel at depth z spans z / f in the world (f: the focal length in pixels).
    const double focal = 0.5 * (FocalX(camera) + FocalY(camera));
    ParallelFor(points.size(), threads, [&](size_t i) {
      const Eigen::Vector3d p = cam_from_world * points[i];
      if (!(p.z() > 0)) return;
      const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
      if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < camera.width && pixel.y() < camera.height)) return;
      distance[i] = std::min(distance[i], Bilinear(outline, pixel) * p.z() / focal);
    });
    progress.Advance();
  }
  return distance;
}

TriangleMesh SilhouetteSurfaceSamples(const VoxelGrid& grid, const ColmapModel& model,
                                      const std::filesystem::path& masks, int threads) {
  const TriangleMesh boundary = HullSurfaceSamples(grid);
  const size_t count = boundary.vertices.size();
  // Seven probes per sample: its centre, and half a voxel either side along each axis
  // for the gradient by central differences.
  const double h = 0.5 * grid.cell_size;
  constexpr int kProbes = 7;
  std::vector<Eigen::Vector3d> probes;
  probes.reserve(kProbes * count);
  for (const Eigen::Vector3d& p : boundary.vertices) {
    probes.push_back(p);
    for (int a = 0; a < 3; ++a) {
      probes.push_back(p + h * Eigen::Vector3d::Unit(a));
      probes.push_back(p - h * Eigen::Vector3d::Unit(a));
    }
  }
  const std::vector<double> distance = SilhouetteDistance(probes, model, masks, threads);
  TriangleMesh samples;
  for (size_t s = 0; s < count; ++s) {
    const double* d = &distance[kProbes * s];
    if (!std::all_of(d, d + kProbes, [](double v) { return std::isfinite(v); })) continue;
    if (std::abs(d[0]) > 3 * h) continue;  // not on the silhouettes: carved free space
    const Eigen::Vector3d gradient((d[1] - d[2]) / (2 * h), (d[3] - d[4]) / (2 * h), (d[5] - d[6]) / (2 * h));
    const double slope = gradient.norm();  // ~1 where the field is a distance
    Eigen::Vector3d position = boundary.vertices[s], normal = boundary.normals[s];
    if (slope > 0.3) {
      // The field grows inwards; one Newton step to its zero, at most 1.5 voxels.
      Eigen::Vector3d step = (d[0] / (slope * slope)) * gradient;
      if (step.norm() > 3 * h) step *= 3 * h / step.norm();
      position -= step;
      normal = -gradient / slope;
    }
    samples.vertices.push_back(position);
    samples.normals.push_back(normal);
    samples.colors.push_back({128, 128, 128});
  }
  return samples;
}

TriangleMesh SamplesNotHidingPoints(const TriangleMesh& samples, const ColmapModel& model,
                                    const std::vector<uint64_t>& point_ids, double margin) {
  std::map<uint32_t, std::vector<Sighting>> seen_by;  // image id -> the points it observes
  for (const uint64_t id : point_ids) {
    const ColmapPoint3D& point = model.points3D.at(id);
    for (const ColmapTrackElement& t : point.track) {
      const auto image = model.images.find(t.image_id);
      if (image == model.images.end()) continue;
      const Eigen::Vector3d p = image->second.CamFromWorld() * point.xyz;
      if (!(p.z() > 0)) continue;
      seen_by[t.image_id].push_back({ImageFromCamera(model.cameras.at(image->second.camera_id).intrinsics, p), p.z()});
    }
  }
  std::vector<uint8_t> votes(samples.vertices.size(), 0);
  for (const auto& [image_id, sightings] : seen_by) {
    const ColmapImage& image = model.images.at(image_id);
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const double radius_px = SightingRadius(sightings);
    // Sightings bucketed in cells of radius_px, so each sample looks at 9 cells only.
    const int columns = static_cast<int>(camera.width / radius_px) + 1, rows = static_cast<int>(camera.height / radius_px) + 1;
    const auto cell_of = [&](const Eigen::Vector2d& pixel) {
      return Eigen::Vector2i(std::clamp(static_cast<int>(pixel.x() / radius_px), 0, columns - 1),
                             std::clamp(static_cast<int>(pixel.y() / radius_px), 0, rows - 1));
    };
    std::vector<std::vector<const Sighting*>> cells(static_cast<size_t>(columns * rows));
    for (const Sighting& s : sightings) {
      const Eigen::Vector2i c = cell_of(s.pixel);
      cells[static_cast<size_t>(c.y() * columns + c.x())].push_back(&s);
    }
    const Rigid3 cam_from_world = image.CamFromWorld();
    for (size_t i = 0; i < samples.vertices.size(); ++i) {
      const Eigen::Vector3d p = cam_from_world * samples.vertices[i];
      if (!(p.z() > 0)) continue;
      const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
      if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < camera.width && pixel.y() < camera.height)) continue;
      const Eigen::Vector2i c = cell_of(pixel);
      bool hides = false;
      for (int y = std::max(0, c.y() - 1); y <= std::min(rows - 1, c.y() + 1) && !hides; ++y)
        for (int x = std::max(0, c.x() - 1); x <= std::min(columns - 1, c.x() + 1) && !hides; ++x)
          for (const Sighting* s : cells[static_cast<size_t>(y * columns + x)]) {
            if ((s->pixel - pixel).norm() <= radius_px && s->depth > p.z() + margin) {
              hides = true;
              break;
            }
          }
      if (hides && votes[i] < 2) ++votes[i];
    }
  }
  TriangleMesh kept;
  for (size_t i = 0; i < samples.vertices.size(); ++i) {
    if (votes[i] >= 2) continue;
    kept.vertices.push_back(samples.vertices[i]);
    kept.normals.push_back(samples.normals[i]);
    kept.colors.push_back(samples.colors[i]);
  }
  return kept;
}

}  // namespace ulr
