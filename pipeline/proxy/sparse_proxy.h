// The proxy from measured points, the route `ulr reconstruct` takes and `ulr import-psz`
// shares: reliable sparse points (inside the masks, where there are masks; else where the
// cameras look), or fused dense points; with masks, the visual hull voted from them fills
// what the points leave open and clips the surface to the silhouettes; poisson_mesher;
// then, for sparse points, the inner wall of an open shell. Or, for sparse points, the
// surface where the rays' free space ends (visibility_cut.h), within the hull.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "io/colmap/colmap_model.h"
#include "io/geometry/mesh.h"
#include "pipeline/colmap/colmap_cli.h"
#include "pipeline/proxy/proxy_surface.h"

namespace ulr {

struct PointProxyInputs {
  const ColmapModel* model = nullptr;   // the cameras, and the sparse points with their tracks
  std::optional<TriangleMesh> dense;    // fused dense points, used instead of the sparse ones
  // Object masks of every image (any naming FindMask knows, by the model's image names),
  // or empty.
  std::filesystem::path masks;
  bool masks_estimated = false;         // estimated masks never earn the tighter share agreeing ones get
  double max_error_px = 2.0;            // sparse points reprojecting farther are not reliable
  int threads = 1;
  std::filesystem::path workspace;      // poisson_mesher's files
  bool reuse = false;                   // meshes an earlier run left in `workspace` may serve (same points: checked)
  std::string command = "reconstruct";  // names the warnings and errors
  // The surface from the points; dense points (no tracks, so no rays) always take Poisson.
  ProxySurface surface = ProxySurface::kPoisson;
};

struct PointProxy {
  TriangleMesh mesh;
  std::string route;  // "points (sparse: 3653 reliable points, ...) + poisson_mesher (...); ..."
  bool ran = false;   // false: poisson_mesher's earlier meshes were reused
  // With ProxySurface::kAuto and sparse points: the visibility cut's surface beside
  // Poisson's (`mesh`), and its route.
  std::optional<TriangleMesh> cut;
  std::string cut_route;
};

// Throws ulr::Error (naming `command`) when fewer than 100 points remain.
PointProxy MeshProxyFromPoints(const ColmapInstallation& colmap, const PointProxyInputs& in);

}  // namespace ulr
