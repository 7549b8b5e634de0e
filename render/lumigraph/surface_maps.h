// The proxy's nearest surface per pixel of a camera, read back to the CPU: where a
// photo sees the proxy, and which point of it, exactly as the blend's depth pre-pass
// finds it (the same shaders and clip space). The appearance fit compares photos of the
// same surface through these.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/mesh.h"
#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"
#include "io/geometry/scene_frame.h"

namespace ulr {

struct SurfaceMap {
  int width = 0;
  int height = 0;
  // Per pixel (row-major, top row first): the nearest proxy point in the renderer's
  // frame (the bundle's local frame minus its scene centre, float), w = 1 where the
  // proxy covers the pixel's centre and 0 elsewhere; and its interpolated normal.
  std::vector<Eigen::Vector4f> position;
  std::vector<Eigen::Vector4f> normal;
  bool Covered(int x, int y) const { return position[static_cast<size_t>(y) * width + x].w() > 0.5f; }
};

class SurfaceMapRenderer {
 public:
  // A current GL context is needed for the renderer's lifetime.
  SurfaceMapRenderer(const TriangleMesh& mesh, const SceneFrame& scene);
  ~SurfaceMapRenderer();
  SurfaceMapRenderer(const SurfaceMapRenderer&) = delete;
  SurfaceMapRenderer& operator=(const SurfaceMapRenderer&) = delete;

  // The map at `camera`'s full size; `cam_from_local` in the bundle's local frame.
  SurfaceMap Render(const PinholeCamera& camera, const Rigid3& cam_from_local);
  // Where the renderer's frame sits in the local frame: local = map position + origin.
  const Eigen::Vector3d& origin() const { return origin_; }

 private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  Eigen::Vector3d origin_;
  double radius_;
};

}  // namespace ulr
