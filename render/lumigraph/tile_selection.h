// Per-tile view lists for the blend: from the depth pre-pass, the ball that
// holds each output tile's visible points, and the views that can matter there
// (view_selection.h proves which). GL-free; the selection pass (selection_pass.h)
// reads the depth back and uploads what this computes.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"
#include "render/lumigraph/view_selection.h"

namespace ulr {

// A source view as the selection sees it, in the frame the tiles' points are in.
struct SelectionView {
  PinholeCamera camera;
  Rigid3 cam_from_frame;
  Eigen::Vector3d center;  // the camera's centre
};

struct TileSelectionSettings {
  int tile_size = 16;               // output pixels per tile side
  bool buehler = false;             // Buehler's k nearest instead of the improved weight
  int k = 4;                        // Buehler's k
  double alpha = 16.0;              // the improved weight's exponent
  double max_dropped_share = 0.0;   // the improved weight's budget (view_selection.h)
  // Added to every tile ball's radius (the frame's units): covers the float rounding of
  // the depth buffer and of the blend's own positions.
  double radius_margin = 0.0;
};

// What the blend reads per tile (std430 layout of `TileList` in lumigraph.frag).
struct TileList {
  uint32_t first = 0;                // into TileViewLists::views
  uint32_t count = 0;
  float log_dropped_weight = -3.0e38f;  // log of the dropped views' largest weight sum; -3e38: none
  float min_dropped_angle = 3.0e38f;    // Buehler: the smallest angle a dropped view can have
};
static_assert(sizeof(TileList) == 16);

struct TileViewLists {
  int tiles_x = 0;
  int tiles_y = 0;
  std::vector<TileList> tiles;   // row-major, tile (x, y) at y * tiles_x + x
  // Each tile's kept views: ascending, or (with a budget, for the improved weight) by
  // their largest possible weight, largest first, so that a pixel can stop early.
  std::vector<uint32_t> views;
  // Per entry of `views`: log of the largest weight it and the entries after it can still
  // add, the dropped views' included (3e38: unbounded). A pixel whose kept weight K
  // already makes exp(this) / (K + exp(this)) fit the budget needs no more of the list.
  std::vector<float> log_rest;
  double mean_kept = 0.0;        // kept views per covered tile
  double max_share_bound = 0.0;  // the largest dropped share any tile allows (improved)
  int covered_tiles = 0;
};

// The balls round each tile's visible points: `depth` holds window depths in [0, 1]
// (1 = nothing drawn) in the framebuffer's row order, `frame_from_ndc` inverts the clip
// matrix the pre-pass drew with. Tiles with nothing drawn get a radius of -1.
std::vector<TileBall> TileBalls(const std::vector<float>& depth, int width, int height, int tile_size,
                                const Eigen::Matrix4d& frame_from_ndc);

// Each covered tile's views. `eye`: the viewer's centre in the same frame.
void SelectTileViews(const std::vector<TileBall>& balls, int tiles_x, int tiles_y,
                     const std::vector<SelectionView>& views, const Eigen::Vector3d& eye,
                     const TileSelectionSettings& settings, TileViewLists& lists);

}  // namespace ulr
