// `ulr info`: what a bundle holds and what it needs on the GPU.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/bundle.h"

namespace ulr {

struct GpuMemoryEstimate {
  int texture_size;       // longest side of a view's texture layer, pixels
  int layer_width;        // the texture array's layer size for this bundle
  int layer_height;
  double color_bytes;     // RGBA8 with a full mip chain, all views
  double depth_bytes;     // 32-bit float depth map per view, no mips
  double total_bytes() const { return color_bytes + depth_bytes; }
};

struct BundleInfo {
  std::filesystem::path directory;
  int views = 0;
  int heldout_views = 0;
  int masked_views = 0;
  std::vector<std::pair<std::string, int>> image_sizes;  // "WxH" -> count, most common first
  double min_focal = 0, max_focal = 0;
  size_t mesh_vertices = 0;
  size_t mesh_faces = 0;
  Eigen::Vector3d bounds_min, bounds_max;  // mesh, local frame
  Eigen::Vector3d origin;
  SceneFrame scene;
  std::string provenance_command;
  std::vector<GpuMemoryEstimate> gpu_memory;  // at 512, 1024, 2048
};

// Reads (and so validates) the bundle and summarizes it. Throws ulr::Error if invalid.
BundleInfo InspectBundle(const std::filesystem::path& directory);

// One texture-array layer holds every view: its size is the largest view scaled so
// its longest side is `texture_size` (never upscaled), with room for the widest and
// the tallest view.
GpuMemoryEstimate EstimateGpuMemory(const Bundle& bundle, int texture_size);

std::string FormatBundleInfo(const BundleInfo& info);
std::string BundleInfoJson(const BundleInfo& info);

}  // namespace ulr
