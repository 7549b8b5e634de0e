#include "pipeline/show/bundle_info.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/core/error.h"

namespace ulr {

BundleInfo InspectBundle(const std::filesystem::path& directory) {
  const Bundle bundle = ReadBundle(directory);
  BundleInfo info;
  info.directory = directory;
  info.views = static_cast<int>(bundle.views.size());
  info.heldout_views = static_cast<int>(bundle.heldout_views.size());
  std::map<std::string, int> sizes;
  info.min_focal = 1e300;
  info.max_focal = 0;
  for (const BundleView& v : bundle.views) {
    if (!v.mask.empty()) ++info.masked_views;
    ++sizes[StrCat(v.camera.width, "x", v.camera.height)];
    info.min_focal = std::min({info.min_focal, v.camera.fx, v.camera.fy});
    info.max_focal = std::max({info.max_focal, v.camera.fx, v.camera.fy});
    info.min_gain = info.min_gain.cwiseMin(v.gain);
    info.max_gain = info.max_gain.cwiseMax(v.gain);
    info.gained_views += v.gain != Eigen::Vector3d::Ones();
  }
  info.image_sizes.assign(sizes.begin(), sizes.end());
  std::stable_sort(info.image_sizes.begin(), info.image_sizes.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  info.mesh_vertices = bundle.mesh.vertices.size();
  info.mesh_faces = bundle.mesh.faces.size();
  const Aabb box = BoundingBox(bundle.mesh);
  info.bounds_min = box.min;
  info.bounds_max = box.max;
  info.origin = bundle.origin;
  info.scene = bundle.scene;
  info.provenance_command = bundle.provenance.command;
  for (int size : {512, 1024, 2048}) info.gpu_memory.push_back(EstimateGpuMemory(bundle.views, size));
  return info;
}

namespace {
std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}
std::string MiB(double bytes) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << bytes / (1024.0 * 1024.0) << " MiB";
  return s.str();
}
}  // namespace

std::string FormatBundleInfo(const BundleInfo& info) {
  std::ostringstream out;
  out << "bundle        " << info.directory.string() << " (valid)\n";
  if (!info.provenance_command.empty()) out << "made by       " << info.provenance_command << "\n";
  out << "views         " << info.views << " in the blend set, " << info.heldout_views
      << " held out, " << info.masked_views << " with masks\n";
  out << "image sizes  ";
  for (const auto& [size, count] : info.image_sizes) out << " " << size << " x" << count;
  out << "\n";
  out.precision(6);
  out << "focal         " << info.min_focal << " .. " << info.max_focal << " px\n";
  out << "mesh          " << info.mesh_vertices << " vertices, " << info.mesh_faces
      << " triangles\n";
  out << "bounds        " << Vec(info.bounds_min) << " .. " << Vec(info.bounds_max)
      << " (local frame)\n";
  out << "origin        " << Vec(info.origin) << " (world = local + origin)\n";
  if (info.gained_views == 0) {
    out << "appearance    as taken (no view has a colour gain)\n";
  } else {
    out << "appearance    " << info.gained_views << " views with a colour gain, R " << info.min_gain.x() << " .. "
        << info.max_gain.x() << ", G " << info.min_gain.y() << " .. " << info.max_gain.y() << ", B "
        << info.min_gain.z() << " .. " << info.max_gain.z() << "\n";
  }
  out << "scene         centre " << Vec(info.scene.center) << ", radius " << info.scene.radius
      << ", up " << Vec(info.scene.up) << "\n";
  out << "GPU memory    (views as RGBA8 + mips, depth maps R32F)\n";
  for (const GpuMemoryEstimate& e : info.gpu_memory) {
    out << "  " << e.texture_size << " px: layers " << e.layer_width << "x" << e.layer_height
        << ", colour " << MiB(e.color_bytes) << " + depth " << MiB(e.depth_bytes) << " = "
        << MiB(e.total_bytes()) << "\n";
  }
  return out.str();
}

std::string BundleInfoJson(const BundleInfo& info) {
  using nlohmann::json;
  const auto vec = [](const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; };
  json sizes = json::object();
  for (const auto& [size, count] : info.image_sizes) sizes[size] = count;
  json memory = json::array();
  for (const GpuMemoryEstimate& e : info.gpu_memory) {
    memory.push_back({{"texture_size", e.texture_size},
                      {"layer", {e.layer_width, e.layer_height}},
                      {"color_bytes", e.color_bytes},
                      {"depth_bytes", e.depth_bytes},
                      {"total_bytes", e.total_bytes()}});
  }
  json j = {{"bundle", info.directory.string()},
            {"views", info.views},
            {"heldout_views", info.heldout_views},
            {"masked_views", info.masked_views},
            {"image_sizes", sizes},
            {"focal_range", {info.min_focal, info.max_focal}},
            {"mesh", {{"vertices", info.mesh_vertices}, {"triangles", info.mesh_faces}}},
            {"bounds", {vec(info.bounds_min), vec(info.bounds_max)}},
            {"origin", vec(info.origin)},
            {"scene", {{"center", vec(info.scene.center)}, {"radius", info.scene.radius},
                       {"up", vec(info.scene.up)}}},
            {"gpu_memory", memory},
            {"appearance", {{"gained_views", info.gained_views}, {"min_gain", vec(info.min_gain)},
                            {"max_gain", vec(info.max_gain)}}}};
  return j.dump(2);
}

void InfoOptions::Check() const {
  if (bundle.empty()) throw Error("info: a bundle is required");
}

std::string RunInfo(const InfoOptions& options) {
  options.Check();
  const BundleInfo info = InspectBundle(options.bundle);
  return options.json ? BundleInfoJson(info) + "\n" : FormatBundleInfo(info);
}

}  // namespace ulr
