// Photo-consistent refinement of a bundle's proxy: each vertex moves along its normal to
// where the photos that see it agree (normalized cross-correlation of small patches
// between a reference view and its neighbours), and Ceres balances that against
// smoothness over the mesh's edges. Photos judge themselves: every few views are kept
// out of the search, and in each region of the mesh the move is kept only where those
// validation views agree better than before and no mask's pixel loses the proxy, so
// refinement never makes a proxy worse as they see it.
#pragma once

#include <filesystem>
#include <string>

#include "io/bundle/bundle.h"

namespace ulr {

struct RefinementOptions {
  double seconds = 60.0;             // time budget (levels stop when it runs out); 0 = off
  int max_image_size = 800;          // views are read grey, box-filtered to at most this long
  double search_share = 0.015;       // search along the normal, +-this share of the radius (first level)
  int levels = 2;                    // coarse to fine: each level searches a third as far
  int steps = 9;                     // positions tried per vertex and level
  int sources = 4;                   // views compared with the reference view, per vertex
  double smoothness = 4.0;           // weight of an edge's difference against one vertex's data
  int validation_every = 4;          // every n-th view validates, never searched
  double region_share = 0.1;         // regions kept or reverted as a whole: cells this share of the radius

  void Check() const;                // throws ulr::Error naming the bad field
};

struct RefinementReport {
  bool ran = false;
  int levels = 0;                    // levels run within the budget
  size_t vertices = 0;
  size_t with_data = 0;              // vertices whose photos gave a clear best position
  double median_move_share = 0.0;    // |move| of the moved vertices, share of the radius
  double validation_before = 0.0;    // mean NCC in the validation views, before and after
  double validation_after = 0.0;
  size_t regions_kept = 0;
  size_t regions_reverted = 0;        // the validation views agreed less after the move
  size_t regions_uncovering = 0;      // the move would have left mask pixels uncovered
  double seconds = 0.0;
  std::string Describe() const;      // one line for the summary
};

// Refines `bundle.mesh` (local frame) against the views of the bundle in `directory`
// (their images and masks), in place. Throws ulr::Error naming an unreadable view.
RefinementReport RefineProxy(Bundle& bundle, const std::filesystem::path& directory,
                             const RefinementOptions& options);

}  // namespace ulr
