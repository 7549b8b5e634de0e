// The visual hull of an object: the space whose every point projects inside the object
// mask of every photo that sees it. It has the true silhouettes but fills concavities
// (a jug's mouth, the bays of a colonnade), so the proxy uses it to fill where the
// sparse points leave gaps and to cut away what lies outside it, never alone.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/colmap/colmap_model.h"
#include "io/geometry/mesh.h"
#include "io/geometry/voxel_grid.h"

namespace ulr {

// How far (voxels) a sparse point must lie behind a hull point for a photo to have seen
// past it, or in front of it to hide it: beyond the hull's own slack of a voxel or two.
inline constexpr double kHullSlackVoxels = 3.0;

// A stand or a turntable in front of the object is outside the masks too, so where a
// photo sees one of the sparse points that are not on the object nearer than a voxel by
// more than `gap` (within the points' spacing in the image), that photo neither sees
// the voxel nor vetoes it: its mask says nothing there.
struct HullOcclusion {
  double gap = 0.0;                 // world units; 0: nothing hides (the proxy: kHullSlackVoxels voxels)
  std::vector<uint64_t> point_ids;  // the points that may hide: those outside most of their photos' masks
};

// Masks are evidence, not law: drawn by hand or thresholded, they sit pixels off the
// outline and now and then cut into the object. One bad mask must not carve away what
// the other photos see, so a voxel is carved only when enough of the photos that see it
// put it outside their masks, by more than a margin.
struct HullVoting {
  int min_vetoes = 2;              // at least this many photos must put a voxel outside
  double min_veto_share = 0.10;    // ... and at least this share of those that see it
  double margin_share = 0.003;     // outside by more than this share of the photo's long side
  double min_margin_px = 1.0;      // ... and at least this many pixels
  // Where the masks agree (none overruled on agreeing_overruled of the hull or more,
  // median |offset| under agreeing_offset_px), the hull is carved again at this share:
  // fuller voting costs accuracy in concavities that exact masks need not pay
  // (docs/benchmarks.md, "Masks as evidence"). Exact masks still leave a lone pixel's worth of
  // vetoes (up to 0.5% of a 64 px sphere's hull); a cut mask leaves 1-6%.
  double agreeing_share = 0.05;
  double agreeing_offset_px = 0.5;
  double agreeing_overruled = 0.01;
  HullOcclusion occlusion;  // none by default
  // The masks' wobble along their outlines, pixels (one standard deviation). Where many
  // photos see a point on their outlines, the k-th lowest of their distances, which
  // SilhouetteDistance returns, lies inwards of the surface by the k-th order statistic
  // of as many wobbles; it is taken out. 0: outlines that do not wobble.
  double wobble_px = 0.0;

  // Every mask is law: one photo carves, at the outline itself.
  static HullVoting Law() {
    HullVoting law;
    law.min_vetoes = 1;
    law.min_veto_share = law.margin_share = law.min_margin_px = law.agreeing_share = 0.0;
    return law;
  }
  // The vetoes that carve a voxel (or clip a face) `seen` photos see.
  int VetoesNeeded(int seen) const {
    return std::max(min_vetoes, static_cast<int>(std::ceil(min_veto_share * seen - 1e-9)));
  }
  double MarginPx(int width, int height) const;
};

// Where each photo's mask outline sits against the others', pixels, > 0 outwards (drawn
// wide), by image id: a hand-drawn or thresholded mask tends to run wide or narrow all
// round, and the least of many silhouettes would follow the narrowest. Subtracted from
// the mask's outline distance wherever the hull reads it. Missing: 0.
using MaskOffsets = std::map<uint32_t, double>;

// A photo whose mask the others overruled: the voxels of the hull that it alone put
// outside its mask, as a share of the hull.
struct OverruledMask {
  std::string image;
  double share = 0.0;
};

struct VisualHull {
  VoxelGrid grid;
  std::vector<OverruledMask> overruled;  // photos that alone vetoed >= 0.5% of the hull, most first
  size_t carved_by_one = 0;              // voxels only one photo put outside (kept)
  size_t kept_hidden = 0;                // voxels kept only because points in front hid them (HullOcclusion)
  std::string Describe() const;          // "2+ of the photos (5%) that see a voxel, 1 px margin; ..."
  std::string rule;                      // the voting rule, in words
  HullVoting voting;                     // the rule it was carved by
};

// Carves `box` at `resolution` voxels along its longest side with the masks of the
// model's images (MASKS/NAME.png, COLMAP's layout; pixels > 0.5 are object), projecting
// through each image's full camera model, by `voting`'s rule. A voxel is kept when at
// least 3 photos see it and too few vetoes carve it. One mask is in memory at a time.
// Throws ulr::Error naming a missing mask.
VisualHull CarveVisualHull(const ColmapModel& model, const std::filesystem::path& masks, const Aabb& box,
                           int resolution, int threads, const HullVoting& voting = {},
                           const MaskOffsets& offsets = {});

// Each mask's offset against a consensus surface (`surface`: points on it, e.g. the
// outline samples of a voted hull): per photo, the median signed outline distance of the
// points within max(`band_px`, 1.25% of its long side) of its outline (its rim: hand-drawn
// masks of 45 MP photos err by tens of pixels), less the median of that over the
// photos, since masks are taken to be right on average. A photo with fewer than 20 rim
// points gets 0. `start`: offsets already known (the distances are read through them and
// the result includes them), for a further round. One mask in memory at a time.
MaskOffsets EstimateMaskOffsets(const std::vector<Eigen::Vector3d>& surface, const ColmapModel& model,
                                const std::filesystem::path& masks, int threads, double band_px = 4.0,
                                const MaskOffsets& start = {});
// The offsets in `rounds` rounds: carve by vote with the offsets so far, estimate more
// from the hull's outline samples.
MaskOffsets MeasureMaskOffsets(const ColmapModel& model, const std::filesystem::path& masks, const Aabb& box,
                               int resolution, int threads, const HullVoting& voting, int rounds);
std::string DescribeMaskOffsets(const MaskOffsets& offsets);
// The median of the offsets' magnitudes, pixels (0 for none).
double MedianOffsetMagnitude(const MaskOffsets& offsets);
// Masks whose outlines sit apart by a median offset also wobble by about that much
// along them, which the offsets (one per mask) do not take out: `voting` with its
// margin widened to 3 times the median |offset| where that is more, so that a wobble
// inwards does not carve, and its wobble_px set to the median |offset|. Masks that
// agree keep the margin they had and no wobble (drawn masks: docs/benchmarks.md,
// "The inner wall" and "A stand in front").
HullVoting WidenedForWobble(const HullVoting& voting, const MaskOffsets& offsets);  // "masks sit -2.1 to +1.9 px from ..."
// Whether the masks agree well enough for HullVoting::agreeing_share: none of them
// overruled on much of `hull`, and their offsets small.
bool MasksAgree(const VisualHull& hull, const MaskOffsets& offsets, const HullVoting& voting);

// Centres of the occupied voxels on the hull's boundary, with outward normals from
// their empty neighbours: the hull surface to within a voxel, normals in 26 directions.
TriangleMesh HullSurfaceSamples(const VoxelGrid& grid);

// The hull's signed distance at each point, world units, positive inside: over the
// photos whose frame the point falls in, the projection's distance to each mask outline
// (pixels, interpolated between pixel centres) times depth over focal length, and of
// those the k-th lowest, k = voting.VetoesNeeded(photos that see it): the point is
// outside by more than t exactly when k photos put it there, the rule the carving
// follows (without its margin). Under HullVoting::Law(), the least. Fewer photos than
// k: the greatest. +infinity where no photo sees the point. Photos that the occlusion
// hides the point from (HullOcclusion) do not count; with a wobble (wobble_px), the k-th
// lowest moves out by its expected bias. One mask in memory at a time.
std::vector<double> SilhouetteDistance(const std::vector<Eigen::Vector3d>& points, const ColmapModel& model,
                                       const std::filesystem::path& masks, int threads,
                                       const HullVoting& voting = HullVoting::Law(),
                                       const MaskOffsets& offsets = {});

// The boundary samples moved onto the silhouette cones, for Poisson meshing: one Newton
// step along the gradient of SilhouetteDistance puts each voxel centre on the surface to
// a fraction of a pixel, and the gradient gives its normal (voxel centres alone lie up to
// half a voxel off). Boundary voxels the masks do not explain (more than 1.5 voxels from
// every outline) give no sample.
TriangleMesh SilhouetteSurfaceSamples(const VoxelGrid& grid, const ColmapModel& model,
                                      const std::filesystem::path& masks, int threads,
                                      const HullVoting& voting = HullVoting::Law(),
                                      const MaskOffsets& offsets = {});

// The samples that hide no measured point. In each photo, the nearest of the points of
// `point_ids` it observes, projected within half their spacing there (2-20 px) of a
// sample: lying more than `margin` (world units) behind the sample, the photo saw past
// it; within `margin`, and the sample facing the photo (within 75 degrees of its normal),
// the photo saw it. A sample is dropped when two or more photos saw past it and no more
// saw it: the hull there is free space silhouettes cannot carve, such as the lid a hull
// puts over a jug's mouth when points inside the mouth are seen. Two photos, so that one
// stray match drops nothing; no fewer than saw it, so that hundreds of photos of a true
// surface do not drop it for the handful whose nearest point is one behind it.
TriangleMesh SamplesNotHidingPoints(const TriangleMesh& samples, const ColmapModel& model,
                                    const std::vector<uint64_t>& point_ids, double margin);
// The same rule as flags, one per sample (true: it hides points, the space is free).
std::vector<bool> HidesSeenPoints(const TriangleMesh& samples, const ColmapModel& model,
                                  const std::vector<uint64_t>& point_ids, double margin);

}  // namespace ulr
