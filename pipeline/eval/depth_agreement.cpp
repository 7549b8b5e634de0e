#include "pipeline/eval/depth_agreement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <opencv2/imgproc.hpp>

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 ToCgal(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

// The faces re-centred on their bounding box's centre in double, so the tree's float
// work (CGAL's inexact constructions are double) does not lose a distant capture.
struct MeshRayCaster::Tree {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Triangle> triangles;
  ::ulr::Tree tree;
};

MeshRayCaster::MeshRayCaster(const TriangleMesh& mesh) : tree_(std::make_unique<Tree>()) {
  internal::CheckFaceIndices(mesh, "MeshRayCaster");
  if (!mesh.vertices.empty()) {
    const Aabb box = BoundingBox(mesh);
    tree_->centre = 0.5 * (box.min + box.max);
  }
  for (const auto& f : mesh.faces) {
    const Triangle t(ToCgal(mesh.vertices[f[0]] - tree_->centre), ToCgal(mesh.vertices[f[1]] - tree_->centre),
                     ToCgal(mesh.vertices[f[2]] - tree_->centre));
    if (!t.is_degenerate()) tree_->triangles.push_back(t);
  }
  tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
}

MeshRayCaster::~MeshRayCaster() = default;

MeshRayCaster::Hit MeshRayCaster::FirstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  Hit out;
  out.distance = std::numeric_limits<double>::infinity();
  if (tree_->triangles.empty()) return out;
  const Eigen::Vector3d o = origin - tree_->centre;
  const Kernel::Ray_3 ray(ToCgal(o), Kernel::Direction_3(direction.x(), direction.y(), direction.z()));
  const auto hit = tree_->tree.first_intersection(ray);
  if (!hit) return out;
  const auto distance = [&](const Kernel::Point_3& p) { return (Eigen::Vector3d(p.x(), p.y(), p.z()) - o).norm(); };
  if (const Kernel::Point_3* p = boost::get<Kernel::Point_3>(&hit->first)) {
    out.distance = distance(*p);
  } else if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&hit->first)) {
    out.distance = std::min(distance(s->source()), distance(s->target()));  // a ray in the face's plane
  } else {
    return out;
  }
  const Kernel::Vector_3 n = hit->second->supporting_plane().orthogonal_vector();
  out.normal = Eigen::Vector3d(n.x(), n.y(), n.z()).normalized();
  return out;
}

void DepthAgreementOptions::Check() const {
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    throw Error(StrCat("depth agreement: the tolerance must be > 0 (got ", tolerance, ")"));
  }
  if (edge_px < 0) throw Error(StrCat("depth agreement: edge_px must be >= 0 (got ", edge_px, ")"));
  if (max_samples == 0) throw Error("depth agreement: max_samples must be > 0");
}

DepthAgreement MeasureDepthAgreement(const MeshRayCaster& proxy, const MeshRayCaster& reference,
                                     const PinholeCamera& camera, const Rigid3& cam_from_frame, const Image& mask,
                                     const DepthAgreementOptions& options) {
  options.Check();
  if (!mask.empty() && (mask.width != camera.width || mask.height != camera.height)) {
    throw Error(StrCat("depth agreement: the mask is ", mask.width, "x", mask.height, " but its camera is ",
                       camera.width, "x", camera.height));
  }
  cv::Mat inside(camera.height, camera.width, CV_8U, cv::Scalar(mask.empty() ? 255 : 0));
  if (!mask.empty()) {
    for (int y = 0; y < mask.height; ++y)
      for (int x = 0; x < mask.width; ++x) inside.at<uint8_t>(y, x) = mask.at(x, y, 0) > 0.5f ? 255 : 0;
    if (options.edge_px > 0) {
      const int k = 2 * options.edge_px + 1;
      cv::erode(inside, inside, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)), cv::Point(-1, -1), 1,
                cv::BORDER_CONSTANT, cv::Scalar(0));
    }
  }
  // An even grid over the image, fine enough to keep max_samples of its pixels.
  const double pixels = static_cast<double>(camera.width) * camera.height;
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(pixels / static_cast<double>(options.max_samples)))));
  const Rigid3 frame_from_cam = Inverse(cam_from_frame);
  const Eigen::Vector3d centre = frame_from_cam.translation;
  DepthAgreement out;
  for (int y = stride / 2; y < camera.height; y += stride) {
    for (int x = stride / 2; x < camera.width; x += stride) {
      if (!inside.at<uint8_t>(y, x)) continue;
      const Eigen::Vector3d direction =
          (frame_from_cam.rotation * camera.Unproject(Eigen::Vector2d(x + 0.5, y + 0.5))).normalized();
      const MeshRayCaster::Hit truth = reference.FirstHit(centre, direction);
      if (!std::isfinite(truth.distance)) continue;  // the mask runs past the reference mesh
      ++out.scored;
      const MeshRayCaster::Hit ours = proxy.FirstHit(centre, direction);
      if (!std::isfinite(ours.distance)) {
        ++out.wrong;
        ++out.missing;
      } else if (std::abs((ours.distance - truth.distance) * direction.dot(truth.normal)) > options.tolerance) {
        ++out.wrong;
      }
    }
  }
  return out;
}

}  // namespace ulr
