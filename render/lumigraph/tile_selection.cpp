#include "render/lumigraph/tile_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace ulr {
namespace {

constexpr double kUnbounded = std::numeric_limits<double>::infinity();
constexpr double kSelectionPi = 3.14159265358979323846;
// Widens every angle range: the blend computes its directions in float (normalize() is
// good to about 1e-6 rad) and uses a view alone within 1.4e-5 rad of the epipole.
constexpr double kAngleMargin = 1e-3;

AngleRange WidenedAngles(const TileBall& ball, const Eigen::Vector3d& camera, const Eigen::Vector3d& eye) {
  const AngleRange a = AngleRangeOverBall(ball, camera, eye);
  return {std::max(0.0, a.min - kAngleMargin), std::min(kSelectionPi, a.max + kAngleMargin)};
}

// log(e^a + e^b), exact at the infinities.
double LogAdd(double a, double b) {
  if (a == kUnbounded || b == kUnbounded) return kUnbounded;
  const double hi = std::max(a, b), lo = std::min(a, b);
  if (hi == -kUnbounded) return -kUnbounded;
  return hi + std::log1p(std::exp(lo - hi));
}

float ToFloatLog(double log_value) {
  return log_value == -kUnbounded ? -3.0e38f : static_cast<float>(std::min(log_value, 3.0e38));
}

// The improved weight: a pixel's share of dropped weight stays within the budget.
// Returns the tile's bound on the dropped share.
double SelectImproved(const TileBall& ball, const std::vector<SelectionView>& views, const Eigen::Vector3d& eye,
                    const TileSelectionSettings& settings, std::vector<LogWeightRange>& ranges,
                    TileList& tile, std::vector<uint32_t>& kept, std::vector<float>& log_rest) {
  ranges.clear();
  for (const SelectionView& v : views) {
    if (BallOutsideView(ball, v.camera, v.cam_from_frame)) {
      ranges.push_back({-kUnbounded, -kUnbounded});
    } else {
      ranges.push_back(ImprovedWeightRange(WidenedAngles(ball, v.center, eye), settings.alpha));
    }
  }
  ViewSelection selection = SelectViews(ranges, settings.max_dropped_share);
  if (settings.max_dropped_share > 0.0) {
    // Heaviest first: a pixel then reaches its budget after the fewest views. (Without a
    // budget the order stays ascending: the sum is then the full loop's, bit for bit.)
    std::stable_sort(selection.kept.begin(), selection.kept.end(),
                     [&](uint32_t a, uint32_t b) { return ranges[a].log_max > ranges[b].log_max; });
  }
  const size_t first = kept.size();
  kept.insert(kept.end(), selection.kept.begin(), selection.kept.end());
  log_rest.resize(kept.size());
  double rest = selection.log_dropped_weight;
  for (size_t j = kept.size(); j-- > first;) {
    rest = LogAdd(rest, ranges[kept[j]].log_max);
    log_rest[j] = ToFloatLog(rest);
  }
  tile.log_dropped_weight = ToFloatLog(selection.log_dropped_weight);
  return selection.dropped_share_bound;
}

// Buehler's k nearest: every view that can be among them somewhere on the tile.
void SelectBuehler(const TileBall& ball, const std::vector<SelectionView>& views, const Eigen::Vector3d& eye,
                   const TileSelectionSettings& settings, std::vector<AngleRange>& angles,
                   std::vector<uint32_t>& visible, TileList& tile, std::vector<uint32_t>& kept) {
  angles.clear();
  visible.clear();
  for (uint32_t i = 0; i < views.size(); ++i) {
    // A view that cannot see the tile is never valid there, so never among the k nearest.
    if (BallOutsideView(ball, views[i].camera, views[i].cam_from_frame)) continue;
    angles.push_back(WidenedAngles(ball, views[i].center, eye));
    visible.push_back(i);
  }
  const std::vector<uint32_t> candidates = KNearestCandidates(angles, settings.k);
  double min_dropped = kUnbounded;
  size_t c = 0;
  for (uint32_t j = 0; j < visible.size(); ++j) {
    if (c < candidates.size() && candidates[c] == j) {
      kept.push_back(visible[j]);
      ++c;
    } else {
      min_dropped = std::min(min_dropped, angles[j].min);
    }
  }
  tile.min_dropped_angle = min_dropped == kUnbounded ? 3.0e38f : static_cast<float>(min_dropped);
}

}  // namespace

std::vector<TileBall> TileBalls(const std::vector<float>& depth, int width, int height, int tile_size,
                                const Eigen::Matrix4d& frame_from_ndc) {
  const int tiles_x = (width + tile_size - 1) / tile_size;
  const int tiles_y = (height + tile_size - 1) / tile_size;
  std::vector<TileBall> balls(static_cast<size_t>(tiles_x) * tiles_y);
  for (int ty = 0; ty < tiles_y; ++ty) {
    for (int tx = 0; tx < tiles_x; ++tx) {
      const int x0 = tx * tile_size, x1 = std::min(width, x0 + tile_size);
      const int y0 = ty * tile_size, y1 = std::min(height, y0 + tile_size);
      float near = 1.0f, far = 0.0f;
      for (int y = y0; y < y1; ++y) {
        const float* row = &depth[static_cast<size_t>(y) * width];
        for (int x = x0; x < x1; ++x) {
          if (!(row[x] < 1.0f)) continue;  // nothing drawn (cleared to 1)
          near = std::min(near, row[x]);
          far = std::max(far, row[x]);
        }
      }
      TileBall& ball = balls[static_cast<size_t>(ty) * tiles_x + tx];
      if (far < near) {
        ball.radius = -1.0;
        continue;
      }
      // The tile's pixels between its nearest and farthest depth lie in the frustum
      // slab these 8 corners span (window depth is monotonic along each ray).
      Eigen::Vector3d corners[8];
      int n = 0;
      for (const int x : {x0, x1}) {
        for (const int y : {y0, y1}) {
          for (const float d : {near, far}) {
            const Eigen::Vector4d ndc(2.0 * x / width - 1.0, 2.0 * y / height - 1.0, 2.0 * d - 1.0, 1.0);
            const Eigen::Vector4d h = frame_from_ndc * ndc;
            corners[n++] = h.head<3>() / h.w();
          }
        }
      }
      Eigen::Vector3d lo = corners[0], hi = corners[0];
      for (const Eigen::Vector3d& c : corners) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
      ball.center = 0.5 * (lo + hi);
      ball.radius = 0.0;
      for (const Eigen::Vector3d& c : corners) ball.radius = std::max(ball.radius, (c - ball.center).norm());
    }
  }
  return balls;
}

void SelectTileViews(const std::vector<TileBall>& balls, int tiles_x, int tiles_y,
                     const std::vector<SelectionView>& views, const Eigen::Vector3d& eye,
                     const TileSelectionSettings& settings, TileViewLists& lists) {
  lists.tiles_x = tiles_x;
  lists.tiles_y = tiles_y;
  lists.tiles.assign(balls.size(), TileList{});
  lists.views.clear();
  lists.log_rest.clear();
  lists.covered_tiles = 0;
  lists.max_share_bound = 0.0;
  std::vector<LogWeightRange> ranges;
  std::vector<AngleRange> angles;
  std::vector<uint32_t> visible;
  for (size_t t = 0; t < balls.size(); ++t) {
    TileList& tile = lists.tiles[t];
    tile.first = static_cast<uint32_t>(lists.views.size());
    if (balls[t].radius < 0.0) continue;  // nothing drawn: no pixel reads the list
    TileBall ball = balls[t];
    ball.radius += settings.radius_margin;
    if (settings.buehler) {
      SelectBuehler(ball, views, eye, settings, angles, visible, tile, lists.views);
    } else {
      lists.max_share_bound =
          std::max(lists.max_share_bound, SelectImproved(ball, views, eye, settings, ranges, tile, lists.views, lists.log_rest));
    }
    tile.count = static_cast<uint32_t>(lists.views.size()) - tile.first;
    lists.log_rest.resize(lists.views.size(), 3.0e38f);  // Buehler: no early stop
    ++lists.covered_tiles;
  }
  lists.mean_kept = lists.covered_tiles > 0 ? static_cast<double>(lists.views.size()) / lists.covered_tiles : 0.0;
}

}  // namespace ulr
