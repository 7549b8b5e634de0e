#include "pipeline/proxy/visual_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <opencv2/imgproc.hpp>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/statistics.h"
#include "io/geometry/camera_model.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "pipeline/progress.h"
#include "pipeline/proxy/field_sampling.h"
#include "pipeline/proxy/parallel_for.h"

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

double OffsetOf(const MaskOffsets& offsets, uint32_t image_id) {
  const auto it = offsets.find(image_id);
  return it == offsets.end() ? 0.0 : it->second;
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

// One photo's sightings bucketed in cells of the search radius, so that the nearest to a
// pixel is found in 9 cells.
class SightingGrid {
 public:
  SightingGrid(std::vector<Sighting> sightings, double radius_px, const CameraIntrinsics& camera)
      : sightings_(std::move(sightings)),
        radius_px_(radius_px),
        columns_(static_cast<int>(camera.width / radius_px) + 1),
        rows_(static_cast<int>(camera.height / radius_px) + 1),
        cells_(static_cast<size_t>(columns_ * rows_)) {
    for (size_t k = 0; k < sightings_.size(); ++k) cells_[CellIndex(CellOf(sightings_[k].pixel))].push_back(k);
  }

  // The sighting nearest to `pixel` within the radius, or null.
  const Sighting* Nearest(const Eigen::Vector2d& pixel) const {
    const Eigen::Vector2i c = CellOf(pixel);
    const Sighting* nearest = nullptr;
    double nearest_px = radius_px_;
    for (int y = std::max(0, c.y() - 1); y <= std::min(rows_ - 1, c.y() + 1); ++y)
      for (int x = std::max(0, c.x() - 1); x <= std::min(columns_ - 1, c.x() + 1); ++x)
        for (const size_t k : cells_[CellIndex({x, y})]) {
          const double d = (sightings_[k].pixel - pixel).norm();
          if (d <= nearest_px) {
            nearest_px = d;
            nearest = &sightings_[k];
          }
        }
    return nearest;
  }

 private:
  Eigen::Vector2i CellOf(const Eigen::Vector2d& pixel) const {
    return {std::clamp(static_cast<int>(pixel.x() / radius_px_), 0, columns_ - 1),
            std::clamp(static_cast<int>(pixel.y() / radius_px_), 0, rows_ - 1)};
  }
  size_t CellIndex(const Eigen::Vector2i& c) const { return static_cast<size_t>(c.y() * columns_ + c.x()); }

  std::vector<Sighting> sightings_;
  double radius_px_;
  int columns_, rows_;
  std::vector<std::vector<size_t>> cells_;
};

// Where each photo sees the points of `point_ids` (by image id; in front of it only).
std::map<uint32_t, std::vector<Sighting>> SightingsByPhoto(const ColmapModel& model,
                                                           const std::vector<uint64_t>& point_ids) {
  std::map<uint32_t, std::vector<Sighting>> seen_by;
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
  return seen_by;
}

// Where each photo sees the points that may hide the object (none without a gap).
std::map<uint32_t, std::vector<Sighting>> OccluderSightings(const ColmapModel& model, const HullOcclusion& occlusion) {
  return occlusion.gap > 0 ? SightingsByPhoto(model, occlusion.point_ids) : std::map<uint32_t, std::vector<Sighting>>{};
}

// What stands in front of the object in one photo: the sparse points it sees outside its
// mask (a stand, a turntable, a hand). Where one of them lies nearer than a point by
// more than the gap, within the points' spacing of it in the image, the photo's mask
// says nothing of that point: outside the mask there means hidden, not free space.
struct Occluders {
  SightingGrid grid;
  double gap = 0;  // world units; 0: nothing hides

  bool Hide(const Eigen::Vector2d& pixel, double depth) const {
    if (!(gap > 0)) return false;
    const Sighting* nearest = grid.Nearest(pixel);
    return nearest != nullptr && nearest->depth < depth - gap;
  }
};

// `sightings`: all of the photo's (SightingsByPhoto); `outline`: its mask's signed
// distance; outside by more than `margin_px`, a sighting is of something else.
Occluders OccludersIn(const std::vector<Sighting>& all, const CameraIntrinsics& camera, const cv::Mat& outline,
                      double margin_px, double gap) {
  std::vector<Sighting> outside;
  // The spacing of all its points (twice the radius a sighting covers on its own line of
  // sight): an occluder's points are as sparse as any, and between two of them is the
  // occluder too.
  const double spacing_px = all.empty() ? 2.0 : 2 * SightingRadius(all);
  for (const Sighting& s : all) {
    const Eigen::Vector2d& q = s.pixel;
    if (!(q.x() >= 0 && q.y() >= 0 && q.x() < camera.width && q.y() < camera.height)) continue;
    if (outline.at<float>(static_cast<int>(q.y()), static_cast<int>(q.x())) < -margin_px) outside.push_back(s);
  }
  return {SightingGrid(std::move(outside), spacing_px, camera), gap};
}

// Whether a photo taken from `centre` sees the surface at `position` within 75 degrees of
// its normal `normal` (unit).
bool FacesPhoto(const Eigen::Vector3d& position, const Eigen::Vector3d& normal, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d to_photo = centre - position;
  const double length = to_photo.norm();
  return length > 0 && normal.dot(to_photo) > 0.26 * length;
}

}  // namespace

double HullVoting::MarginPx(int width, int height) const {
  return std::max(min_margin_px, margin_share * std::max(width, height));
}

std::string VisualHull::Describe() const {
  std::string text = StrCat(rule, "; ", carved_by_one, " voxels only one photo put outside its mask kept");
  if (voting.occlusion.gap > 0) {
    text += StrCat("; ", kept_hidden, " voxels kept where a sparse point off the object stands in front of them in the photos that put them outside (a stand)");
  }
  if (!overruled.empty()) {
    text += "; masks the others overruled:";
    for (size_t i = 0; i < overruled.size() && i < 5; ++i) {
      text += StrCat(i ? ", " : " ", overruled[i].image, " (", Fixed(100 * overruled[i].share, 1), "% of the hull)");
    }
    if (overruled.size() > 5) text += StrCat(" and ", overruled.size() - 5, " more");
  }
  return text;
}

VisualHull CarveVisualHull(const ColmapModel& model, const std::filesystem::path& masks, const Aabb& box,
                           int resolution, int threads, const HullVoting& voting, const MaskOffsets& offsets) {
  if (resolution < 2) throw Error("visual hull: resolution must be >= 2");
  if (voting.min_vetoes < 1 || !(voting.min_veto_share >= 0 && voting.min_veto_share <= 1)) {
    throw Error("visual hull: at least one veto, and a share in [0, 1]");
  }
  const double voxel_size = (box.max - box.min).maxCoeff() / resolution;
  if (!(voxel_size > 0)) throw Error("visual hull: empty bounding box");
  VisualHull hull;
  VoxelGrid& grid = hull.grid;
  static_cast<CellLattice&>(grid) = CellLattice::Covering(box, voxel_size);
  const size_t count = grid.CellCount();
  grid.occupied.assign(count, 0);
  // Per voxel: photos whose frame it falls in, photos that put it outside their mask
  // (beyond the margin), and the first of those (its index + 1), to name a lone veto.
  std::vector<uint16_t> seen(count, 0), vetoes(count, 0), first_veto(count, 0);
  std::vector<uint16_t> hidden(count, 0);  // vetoes a point in front excused
  // A voxel with this many vetoes is carved whatever else sees it: no need to look again.
  const auto photos = model.images.size();
  const auto certain = static_cast<uint16_t>(voting.VetoesNeeded(static_cast<int>(photos)));
  std::vector<std::string> names;

  auto sightings = OccluderSightings(model, voting.occlusion);
  Progress progress("visual hull (photos carved)", photos);
  for (const auto& [id, image] : model.images) {
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const cv::Mat outline = SignedOutlineDistance(ReadMaskOf(masks, image, camera));
    // Outside by the margin, from where the mask's outline would be without its offset.
    const float margin = static_cast<float>(voting.MarginPx(camera.width, camera.height) - OffsetOf(offsets, id));
    const Occluders occluders = OccludersIn(sightings[id], camera, outline, margin, voting.occlusion.gap);
    const Rigid3 cam_from_world = image.CamFromWorld();
    names.push_back(image.name);
    const auto photo = static_cast<uint16_t>(names.size());
    // Each thread carves its own z-slabs: no voxel is touched by two threads.
    ParallelFor(static_cast<size_t>(grid.size.z()), threads, [&](size_t slab) {
      const int z = static_cast<int>(slab);
      for (int y = 0; y < grid.size.y(); ++y)
        for (int x = 0; x < grid.size.x(); ++x) {
          const size_t i = grid.Index(x, y, z);
          if (vetoes[i] >= certain) continue;
          const Eigen::Vector3d p = cam_from_world * grid.Center(x, y, z);
          if (!(p.z() > 0)) continue;
          const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
          if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < camera.width && pixel.y() < camera.height)) continue;
          const bool outside = outline.at<float>(static_cast<int>(pixel.y()), static_cast<int>(pixel.x())) < -margin;
          if (outside && occluders.Hide(pixel, p.z())) {
            ++hidden[i];  // the photo does not see it
            continue;
          }
          ++seen[i];
          if (outside && vetoes[i]++ == 0) first_veto[i] = photo;
        }
    });
    progress.Advance();
  }
  std::vector<size_t> lone(names.size() + 1, 0);
  size_t kept = 0;
  for (size_t i = 0; i < count; ++i) {
    const bool carved = vetoes[i] >= voting.VetoesNeeded(seen[i]);
    if (carved || seen[i] < 3) continue;
    grid.occupied[i] = 1;
    ++kept;
    if (hidden[i] > 0 && vetoes[i] + hidden[i] >= voting.VetoesNeeded(seen[i] + hidden[i])) ++hull.kept_hidden;
    if (vetoes[i] == 1) {
      ++lone[first_veto[i]];
      ++hull.carved_by_one;
    }
  }
  for (size_t k = 1; k < lone.size(); ++k) {
    const double share = kept ? static_cast<double>(lone[k]) / static_cast<double>(kept) : 0.0;
    if (share >= 0.005) hull.overruled.push_back({names[k - 1], share});
  }
  std::sort(hull.overruled.begin(), hull.overruled.end(),
            [](const OverruledMask& a, const OverruledMask& b) { return a.share > b.share; });
  hull.voting = voting;
  hull.rule = StrCat("a voxel carved where ", voting.min_vetoes, "+ photos and ", Fixed(100 * voting.min_veto_share, 0),
                     "% of those that see it put it outside their masks by over max(", Fixed(voting.min_margin_px, 1),
                     " px, ", Fixed(100 * voting.margin_share, 1), "% of the long side)");
  if (voting.wobble_px > 0) {
    hull.rule += StrCat(", outlines wobbling ", Fixed(voting.wobble_px, 1), " px read without their order statistic's bias");
  }
  return hull;
}

MaskOffsets EstimateMaskOffsets(const std::vector<Eigen::Vector3d>& surface, const ColmapModel& model,
                                const std::filesystem::path& masks, int threads, double band_px,
                                const MaskOffsets& start) {
  constexpr size_t kMinRimPoints = 20;
  MaskOffsets offsets;
  std::vector<float> distance(surface.size());
  Progress progress("visual hull (mask offsets)", model.images.size());
  for (const auto& [id, image] : model.images) {
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const cv::Mat outline = SignedOutlineDistance(ReadMaskOf(masks, image, camera));
    const Rigid3 cam_from_world = image.CamFromWorld();
    const double known = OffsetOf(start, id);
    ParallelFor(surface.size(), threads, [&](size_t i) {
      distance[i] = std::numeric_limits<float>::infinity();
      const Eigen::Vector3d p = cam_from_world * surface[i];
      if (!(p.z() > 0)) return;
      const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
      if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < camera.width && pixel.y() < camera.height)) return;
      distance[i] = static_cast<float>(SampleBilinear(outline, pixel) - known);
    });
    const double band = std::max(band_px, 0.0125 * std::max(camera.width, camera.height));
    std::vector<double> rim;
    for (const float d : distance) {
      if (std::abs(d) < band) rim.push_back(d);
    }
    offsets[id] = known + (rim.size() >= kMinRimPoints ? Median(std::move(rim)) : 0.0);
    progress.Advance();
  }
  if (offsets.empty()) return offsets;
  std::vector<double> all;
  for (const auto& [id, offset] : offsets) all.push_back(offset);
  const double typical = Median(std::move(all));
  for (auto& [id, offset] : offsets) offset -= typical;
  return offsets;
}

MaskOffsets MeasureMaskOffsets(const ColmapModel& model, const std::filesystem::path& masks, const Aabb& box,
                               int resolution, int threads, const HullVoting& voting, int rounds) {
  MaskOffsets offsets;
  for (int round = 0; round < rounds; ++round) {
    const VisualHull voted = CarveVisualHull(model, masks, box, resolution, threads, voting, offsets);
    const TriangleMesh outline = SilhouetteSurfaceSamples(voted.grid, model, masks, threads, voting, offsets);
    offsets = EstimateMaskOffsets(outline.vertices, model, masks, threads, 4.0, offsets);
  }
  return offsets;
}

double MedianOffsetMagnitude(const MaskOffsets& offsets) {
  std::vector<double> magnitude;
  for (const auto& [id, offset] : offsets) magnitude.push_back(std::abs(offset));
  return Median(std::move(magnitude));
}

HullVoting WidenedForWobble(const HullVoting& voting, const MaskOffsets& offsets) {
  constexpr double kWobblePerOffset = 3.0;
  HullVoting widened = voting;
  widened.min_margin_px = std::max(voting.min_margin_px, kWobblePerOffset * MedianOffsetMagnitude(offsets));
  if (widened.min_margin_px > voting.min_margin_px) widened.wobble_px = MedianOffsetMagnitude(offsets);
  return widened;
}

std::string DescribeMaskOffsets(const MaskOffsets& offsets) {
  if (offsets.empty()) return "no mask offsets measured";
  double low = 0, high = 0;
  for (const auto& [id, offset] : offsets) {
    low = std::min(low, offset);
    high = std::max(high, offset);
  }
  return StrCat("mask outlines sit ", Fixed(low, 1), " to +", Fixed(high, 1), " px from the others' (median |offset| ",
                Fixed(MedianOffsetMagnitude(offsets), 1), " px), corrected");
}

bool MasksAgree(const VisualHull& hull, const MaskOffsets& offsets, const HullVoting& voting) {
  for (const OverruledMask& m : hull.overruled) {
    if (m.share >= voting.agreeing_overruled) return false;
  }
  return offsets.empty() || MedianOffsetMagnitude(offsets) < voting.agreeing_offset_px;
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
                                       const std::filesystem::path& masks, int threads, const HullVoting& voting,
                                       const MaskOffsets& offsets) {
  // Each point keeps its `slots` lowest distances, ascending, and how many photos saw it.
  const size_t slots = static_cast<size_t>(voting.VetoesNeeded(static_cast<int>(model.images.size())));
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<double> lowest(points.size() * slots, kNone);
  std::vector<int> seen(points.size(), 0);
  // Per point, the photos that see it on their outlines (within the wobble's reach), and
  // the sum of their pixels' size there, for the order statistic's correction.
  const double on_outline_px = 2 * voting.wobble_px + 0.5;
  std::vector<int> on_outline(points.size(), 0);
  std::vector<double> pixel_size(points.size(), 0.0);
  auto sightings = OccluderSightings(model, voting.occlusion);
  Progress progress("visual hull (outlines)", model.images.size());
  for (const auto& [id, image] : model.images) {
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const cv::Mat outline = SignedOutlineDistance(ReadMaskOf(masks, image, camera));
    const Rigid3 cam_from_world = image.CamFromWorld();
    // A pixel at depth z spans z / f in the world (f: the focal length in pixels).
    const double focal = 0.5 * (FocalX(camera) + FocalY(camera));
    const double offset = OffsetOf(offsets, id);
    const double margin = voting.MarginPx(camera.width, camera.height) - offset;
    const Occluders occluders = OccludersIn(sightings[id], camera, outline, margin, voting.occlusion.gap);
    ParallelFor(points.size(), threads, [&](size_t i) {
      const Eigen::Vector3d p = cam_from_world * points[i];
      if (!(p.z() > 0)) return;
      const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
      if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < camera.width && pixel.y() < camera.height)) return;
      const double inside_px = SampleBilinear(outline, pixel);
      if (inside_px < -margin && occluders.Hide(pixel, p.z())) return;  // as the carving has it
      ++seen[i];
      if (std::abs(inside_px - offset) < on_outline_px) {
        ++on_outline[i];
        pixel_size[i] += p.z() / focal;
      }
      double d = (inside_px - offset) * p.z() / focal;
      double* kept = &lowest[i * slots];
      for (size_t k = 0; k < slots; ++k) {
        if (d < kept[k]) std::swap(d, kept[k]);  // insertion into the sorted slots
      }
    });
    progress.Advance();
  }
  std::vector<double> distance(points.size(), kNone);
  for (size_t i = 0; i < points.size(); ++i) {
    if (seen[i] == 0) continue;
    const int k = std::min({voting.VetoesNeeded(seen[i]), seen[i], static_cast<int>(slots)});
    distance[i] = lowest[i * slots + static_cast<size_t>(k - 1)];
    if (voting.wobble_px > 0) {
      // Where many photos see the point on their wobbling outlines, the k-th lowest of
      // their distances lies inwards of the surface by the k-th order statistic.
      const double low = ExpectedNormalOrderStatistic(k, on_outline[i]);
      if (low < 0) distance[i] -= low * voting.wobble_px * pixel_size[i] / on_outline[i];
    }
  }
  return distance;
}

TriangleMesh SilhouetteSurfaceSamples(const VoxelGrid& grid, const ColmapModel& model,
                                      const std::filesystem::path& masks, int threads, const HullVoting& voting,
                                      const MaskOffsets& offsets) {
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
  const std::vector<double> distance = SilhouetteDistance(probes, model, masks, threads, voting, offsets);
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

std::vector<bool> HidesSeenPoints(const TriangleMesh& samples, const ColmapModel& model,
                                  const std::vector<uint64_t>& point_ids, double margin) {
  const std::map<uint32_t, std::vector<Sighting>> seen_by = SightingsByPhoto(model, point_ids);
  // Per sample, the photos whose nearest sighting lies past it, and the photos facing it
  // whose nearest sighting lies on it (docs/benchmarks.md, "The hiding vote").
  std::vector<int> seen_past(samples.vertices.size(), 0), seen_on(samples.vertices.size(), 0);
  for (const auto& [image_id, sightings] : seen_by) {
    const ColmapImage& image = model.images.at(image_id);
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const SightingGrid grid(sightings, SightingRadius(sightings), camera);
    const Rigid3 cam_from_world = image.CamFromWorld();
    const Eigen::Vector3d centre = CameraCenter(cam_from_world);
    for (size_t i = 0; i < samples.vertices.size(); ++i) {
      const Eigen::Vector3d p = cam_from_world * samples.vertices[i];
      if (!(p.z() > 0)) continue;
      const Eigen::Vector2d pixel = ImageFromCamera(camera, p);
      if (!(pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < camera.width && pixel.y() < camera.height)) continue;
      const Sighting* nearest = grid.Nearest(pixel);
      if (nearest == nullptr) continue;
      if (nearest->depth > p.z() + margin) {
        ++seen_past[i];
      } else if (nearest->depth > p.z() - margin && FacesPhoto(samples.vertices[i], samples.normals[i], centre)) {
        // Seen edge-on, a sample's neighbours in the image lie at any depth along the
        // outline: only a photo facing it says it is there.
        ++seen_on[i];
      }  // nearer than the sample: hidden in this photo, which says nothing
    }
  }
  std::vector<bool> hides(samples.vertices.size());
  for (size_t i = 0; i < samples.vertices.size(); ++i) hides[i] = seen_past[i] >= 2 && seen_past[i] >= seen_on[i];
  return hides;
}

TriangleMesh SamplesNotHidingPoints(const TriangleMesh& samples, const ColmapModel& model,
                                    const std::vector<uint64_t>& point_ids, double margin) {
  const std::vector<bool> hides = HidesSeenPoints(samples, model, point_ids, margin);
  TriangleMesh kept;
  for (size_t i = 0; i < samples.vertices.size(); ++i) {
    if (hides[i]) continue;
    kept.vertices.push_back(samples.vertices[i]);
    kept.normals.push_back(samples.normals[i]);
    kept.colors.push_back(samples.colors[i]);
  }
  return kept;
}

}  // namespace ulr
