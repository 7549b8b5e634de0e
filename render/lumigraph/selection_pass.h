// The view-selection pass: after the depth pre-pass, each output tile's
// list of the views that can matter there (tile_selection.h), for the blend to loop
// over instead of every view. A first step on the CPU: the depth is read back and the
// lists uploaded each frame (a compute pass would keep it on the GPU).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "render/gl/growing_buffer.h"
#include "render/gl/geometry_buffer.h"
#include "render/lumigraph/tile_selection.h"

namespace ulr {

class SelectionPass {
 public:
  explicit SelectionPass(std::vector<SelectionView> views) : views_(std::move(views)) {}

  // Reads `target`'s depth (the pre-pass's), selects each tile's views and uploads the
  // lists. `clip_from_frame`: the matrix the pre-pass drew with; `eye`: the viewer's
  // centre, both in the views' frame.
  void Run(const GeometryBuffer& target, const Eigen::Matrix4d& clip_from_frame, const Eigen::Vector3d& eye,
           const TileSelectionSettings& settings);
  // Binds the tile headers, the view lists and the pixel counts (lumigraph.frag's
  // bindings 1, 2 and 3), the counts zeroed.
  void Bind();
  // Pixels the last pre-pass drew, and those of them whose blend fell back from the
  // tile's list to every view (waits for the blend to finish).
  std::pair<uint64_t, uint32_t> PixelCounts() const;

  const TileViewLists& lists() const { return lists_; }
  double last_cpu_milliseconds() const { return cpu_ms_; }

 private:
  std::vector<SelectionView> views_;
  std::vector<float> depth_;  // reused frame to frame
  TileViewLists lists_;
  struct Entry {  // std430 `TileEntry` in lumigraph.frag
    uint32_t view;
    float log_rest;
  };
  std::vector<Entry> entries_;  // reused frame to frame
  gl::GrowingBuffer tiles_;
  gl::GrowingBuffer indices_;
  gl::Buffer counts_;
  double cpu_ms_ = 0.0;
  uint64_t drawn_pixels_ = 0;
};

}  // namespace ulr
