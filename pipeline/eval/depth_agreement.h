// Whether the proxy is where the object is, seen from a view: the share of the view's
// mask whose proxy depth is off from a reference mesh's. Coverage cannot see a hole
// that shows the far wall (the far wall covers the mask); depth can. The depth error is
// read along the reference surface's normal (the distance from the proxy's point on the
// pixel's ray to the reference's tangent plane there), so that a proxy a hair off the
// surface is not wrong all along the silhouette, where rays graze it.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "io/geometry/mesh.h"
#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"
#include "io/image/image.h"

namespace ulr {

// First hits of rays on a mesh (an AABB tree of its faces, CGAL).
class MeshRayCaster {
 public:
  explicit MeshRayCaster(const TriangleMesh& mesh);
  ~MeshRayCaster();
  MeshRayCaster(const MeshRayCaster&) = delete;
  MeshRayCaster& operator=(const MeshRayCaster&) = delete;
  struct Hit {
    double distance = 0.0;                         // along the ray; +infinity: no face hit
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // the face's unit normal
  };
  // The nearest face along the unit `direction` from `origin`.
  Hit FirstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

struct DepthAgreementOptions {
  double tolerance = 0.0;  // world units: a proxy depth further off the reference's is wrong (required > 0)
  // Mask pixels within this many pixels of the mask's outline are not scored: a ray
  // grazing the silhouette meets the surface or misses it by a hair's width.
  int edge_px = 2;
  size_t max_samples = 100000;  // pixels ray-cast at most (an even grid of the mask)
  void Check() const;
};

struct DepthAgreement {
  size_t scored = 0;   // mask pixels scored (inside the mask, off its edge, on the reference mesh)
  size_t wrong = 0;    // of those, the proxy's point off by more than the tolerance, or no proxy at all
  size_t missing = 0;  // of the wrong, no proxy at all
  double WrongShare() const { return scored ? static_cast<double>(wrong) / static_cast<double>(scored) : 0.0; }
};

// Both meshes and `cam_from_frame` in one frame. `mask` (> 0.5 is object) must be the
// camera's size; an empty mask scores every pixel the reference mesh covers.
DepthAgreement MeasureDepthAgreement(const MeshRayCaster& proxy, const MeshRayCaster& reference,
                                     const PinholeCamera& camera, const Rigid3& cam_from_frame, const Image& mask,
                                     const DepthAgreementOptions& options);

}  // namespace ulr
