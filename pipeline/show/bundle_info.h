// `ulr info`: what a bundle holds and what it needs on the GPU.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/bundle/bundle.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {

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
  // The blend views' appearance gains (BundleView::gain), each channel's least and
  // greatest; gained_views: views whose gain is not 1.
  Eigen::Vector3d min_gain = Eigen::Vector3d::Ones(), max_gain = Eigen::Vector3d::Ones();
  int gained_views = 0;
};

// Reads (and so validates) the bundle and summarizes it. Throws ulr::Error if invalid.
BundleInfo InspectBundle(const std::filesystem::path& directory);

std::string FormatBundleInfo(const BundleInfo& info);
std::string BundleInfoJson(const BundleInfo& info);

// `ulr info BUNDLE [--json]`: the bundle inspected, as text or as one line of JSON.
struct InfoOptions {
  std::filesystem::path bundle;  // bundle directory
  bool json = false;             // print JSON instead of text
  void Check() const;            // throws ulr::Error naming the bad option
};
std::string RunInfo(const InfoOptions& options);

}  // namespace ulr
