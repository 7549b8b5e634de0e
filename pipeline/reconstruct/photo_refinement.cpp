#include "pipeline/reconstruct/photo_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include <ceres/ceres.h>
#include <opencv2/imgproc.hpp>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/geometry/mesh.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "pipeline/progress.h"
#include "pipeline/proxy/field_sampling.h"

namespace ulr {
namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr int kPatch = 5;            // samples per side of a patch
constexpr double kPatchSpacingPx = 1.5;  // between samples, in the reference view's pixels
constexpr double kMinCosine = 0.3;   // views beyond ~72 degrees from the normal do not judge
constexpr double kDepthTolerance = 0.01;  // relative: a point this far behind the depth map is hidden
constexpr size_t kMinRegionSamples = 5;
constexpr double kRegionVertices = 50;

// One view at the working size: grey values, its mask, and the proxy's depth from it.
struct WorkingView {
  PinholeCamera camera;
  Rigid3 cam_from_local;
  Vector3d centre;
  cv::Mat grey;   // CV_32F
  cv::Mat mask;   // CV_8U, nonzero = object; empty: everywhere
  cv::Mat depth;  // CV_32F camera z of the nearest face, +inf where none
  bool validation = false;
};

cv::Mat ToGrey(const Image& image) {
  cv::Mat grey(image.height, image.width, CV_32F);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      grey.at<float>(y, x) = image.channels >= 3 ? 0.299f * image.at(x, y, 0) + 0.587f * image.at(x, y, 1) +
                                                       0.114f * image.at(x, y, 2)
                                                 : image.at(x, y, 0);
    }
  return grey;
}

// Reads a view grey and scaled to at most `max_size` long; the camera scales with it
// (pixel edges stay pixel edges, so the principal point scales as the focal length).
WorkingView LoadView(const BundleView& view, const fs::path& directory, int max_size, bool validation) {
  WorkingView out;
  out.cam_from_local = view.cam_from_local;
  out.centre = CameraCenter(view.cam_from_local);
  out.validation = validation;
  const fs::path file = directory / view.image;
  const Image image = ReadImage(file);
  if (image.width != view.camera.width || image.height != view.camera.height) {
    ThrowIn(file, StrCat("is ", image.width, "x", image.height, ", its camera ", view.camera.width, "x",
                         view.camera.height));
  }
  const double scale = std::min(1.0, static_cast<double>(max_size) / std::max(image.width, image.height));
  const cv::Size size(std::max(1, static_cast<int>(std::lround(image.width * scale))),
                      std::max(1, static_cast<int>(std::lround(image.height * scale))));
  cv::resize(ToGrey(image), out.grey, size, 0, 0, cv::INTER_AREA);
  const double sx = static_cast<double>(size.width) / image.width, sy = static_cast<double>(size.height) / image.height;
  out.camera = {size.width, size.height, view.camera.fx * sx, view.camera.fy * sy, view.camera.cx * sx,
                view.camera.cy * sy};
  if (!view.mask.empty()) {
    const Image mask = ReadMask(directory / view.mask);
    cv::Mat m(mask.height, mask.width, CV_32F);
    for (int y = 0; y < mask.height; ++y)
      for (int x = 0; x < mask.width; ++x) m.at<float>(y, x) = mask.at(x, y, 0);
    cv::resize(m, m, size, 0, 0, cv::INTER_AREA);
    out.mask = m > 0.99f;  // only pixels wholly inside: the mask gates what blends
  }
  return out;
}

// The nearest face's camera depth at each pixel centre (1/z interpolated, which is exact
// for a plane seen in perspective).
cv::Mat RasterizeDepth(const TriangleMesh& mesh, const WorkingView& view) {
  cv::Mat depth(view.camera.height, view.camera.width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  std::vector<Vector3d> in_cam(mesh.vertices.size());
  std::vector<Vector2d> pixel(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    in_cam[i] = view.cam_from_local * mesh.vertices[i];
    if (in_cam[i].z() > 1e-9) pixel[i] = view.camera.Project(in_cam[i]);
  }
  for (const auto& f : mesh.faces) {
    const Vector3d &a = in_cam[f[0]], &b = in_cam[f[1]], &c = in_cam[f[2]];
    if (!(a.z() > 1e-9 && b.z() > 1e-9 && c.z() > 1e-9)) continue;
    const Vector2d &pa = pixel[f[0]], &pb = pixel[f[1]], &pc = pixel[f[2]];
    const double area = (pb - pa).x() * (pc - pa).y() - (pb - pa).y() * (pc - pa).x();
    if (!(std::abs(area) > 1e-12)) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({pa.x(), pb.x(), pc.x()}) - 0.5)));
    const int x1 = std::min(view.camera.width - 1, static_cast<int>(std::ceil(std::max({pa.x(), pb.x(), pc.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({pa.y(), pb.y(), pc.y()}) - 0.5)));
    const int y1 = std::min(view.camera.height - 1, static_cast<int>(std::ceil(std::max({pa.y(), pb.y(), pc.y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Vector2d p(x + 0.5, y + 0.5);
        const auto edge = [&](const Vector2d& u, const Vector2d& v) {
          return ((v - u).x() * (p - u).y() - (v - u).y() * (p - u).x()) / area;
        };
        const double wa = edge(pb, pc), wb = edge(pc, pa), wc = edge(pa, pb);
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const double z = 1.0 / (wa / a.z() + wb / b.z() + wc / c.z());
        float& d = depth.at<float>(y, x);
        if (z < d) d = static_cast<float>(z);
      }
  }
  return depth;
}

bool InFrame(const PinholeCamera& camera, const Vector2d& pixel) {
  return pixel.x() >= 0.5 && pixel.y() >= 0.5 && pixel.x() <= camera.width - 0.5 && pixel.y() <= camera.height - 0.5;
}

// The pixel `point` (local frame) falls in, with its camera depth; false behind the
// camera or out of frame.
bool PixelOf(const WorkingView& view, const Vector3d& point, int& x, int& y, double& depth) {
  const Vector3d p = view.cam_from_local * point;
  if (!(p.z() > 0)) return false;
  const Vector2d pixel = view.camera.Project(p);
  if (!InFrame(view.camera, pixel)) return false;
  x = std::min(static_cast<int>(pixel.x()), view.camera.width - 1);
  y = std::min(static_cast<int>(pixel.y()), view.camera.height - 1);
  depth = p.z();
  return true;
}

// Whether `view` sees `point` (local frame): in front, in frame, inside its mask, not
// behind the proxy, and facing it within kMinCosine. Returns the cosine, or 0.
double Sees(const WorkingView& view, const Vector3d& point, const Vector3d& normal) {
  const Vector3d to_camera = (view.centre - point).normalized();
  const double cosine = normal.dot(to_camera);
  if (!(cosine > kMinCosine)) return 0.0;
  int x = 0, y = 0;
  double z = 0;
  if (!PixelOf(view, point, x, y, z)) return 0.0;
  if (!view.mask.empty() && !view.mask.at<uint8_t>(y, x)) return 0.0;
  const float depth = view.depth.at<float>(y, x);
  if (std::isfinite(depth) && z > depth * (1.0 + kDepthTolerance)) return 0.0;
  return cosine;
}

// The views that judge a vertex: a reference (the one facing it most) and sources.
struct Judges {
  int reference = -1;
  std::vector<int> sources;     // training views
  std::vector<int> validators;  // validation views (at most 2)
};

Judges ChooseJudges(const std::vector<WorkingView>& views, const Vector3d& point, const Vector3d& normal, int sources) {
  std::vector<std::pair<double, int>> training, validation;
  for (size_t v = 0; v < views.size(); ++v) {
    const double cosine = Sees(views[v], point, normal);
    if (cosine > 0) (views[v].validation ? validation : training).push_back({cosine, static_cast<int>(v)});
  }
  std::sort(training.rbegin(), training.rend());
  std::sort(validation.rbegin(), validation.rend());
  Judges judges;
  if (training.size() < 2) return judges;
  judges.reference = training[0].second;
  for (size_t i = 1; i < training.size() && static_cast<int>(judges.sources.size()) < sources; ++i) {
    judges.sources.push_back(training[i].second);
  }
  for (size_t i = 0; i < validation.size() && i < 2; ++i) judges.validators.push_back(validation[i].second);
  return judges;
}

// A patch of kPatch x kPatch points on the tangent plane at `point`, one and a half
// reference pixels apart.
std::vector<Vector3d> Patch(const WorkingView& reference, const Vector3d& point, const Vector3d& normal) {
  const Vector3d helper = std::abs(normal.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d t1 = normal.cross(helper).normalized(), t2 = normal.cross(t1);
  const double depth = (reference.cam_from_local * point).z();
  const double spacing = kPatchSpacingPx * depth / reference.camera.fx;
  std::vector<Vector3d> patch;
  for (int j = 0; j < kPatch; ++j)
    for (int i = 0; i < kPatch; ++i) {
      patch.push_back(point + spacing * ((i - kPatch / 2) * t1 + (j - kPatch / 2) * t2));
    }
  return patch;
}

// Grey values of the patch in a view; false where a sample leaves the frame.
bool Sample(const WorkingView& view, const std::vector<Vector3d>& patch, std::vector<double>& values) {
  values.resize(patch.size());
  for (size_t k = 0; k < patch.size(); ++k) {
    const Vector3d p = view.cam_from_local * patch[k];
    if (!(p.z() > 0)) return false;
    const Vector2d pixel = view.camera.Project(p);
    if (!InFrame(view.camera, pixel)) return false;
    values[k] = SampleBilinear(view.grey, pixel);
  }
  return true;
}

// Normalized cross-correlation; NaN for a flat patch (no texture: no evidence).
double Ncc(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (size_t k = 0; k < a.size(); ++k) ma += a[k], mb += b[k];
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    sab += (a[k] - ma) * (b[k] - mb);
    saa += (a[k] - ma) * (a[k] - ma);
    sbb += (b[k] - mb) * (b[k] - mb);
  }
  constexpr double kFlat = 1e-4;  // variance sum of a patch with no texture to speak of
  if (saa < kFlat || sbb < kFlat) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

// Agreement of the views at `point`: the reference patch against each source, the worst
// source left out when there are three or more (a highlight or an occluder in one view
// must not decide). NaN without evidence.
double Agreement(const std::vector<WorkingView>& views, const Judges& judges, const std::vector<int>& others,
                 const Vector3d& point, const Vector3d& normal) {
  const std::vector<Vector3d> patch = Patch(views[judges.reference], point, normal);
  std::vector<double> reference, values;
  if (!Sample(views[judges.reference], patch, reference)) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> scores;
  for (const int v : others) {
    if (!Sample(views[v], patch, values)) continue;
    const double ncc = Ncc(reference, values);
    if (std::isfinite(ncc)) scores.push_back(ncc);
  }
  if (scores.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(scores.begin(), scores.end());
  const size_t drop = scores.size() >= 3 ? 1 : 0;
  double sum = 0;
  for (size_t i = drop; i < scores.size(); ++i) sum += scores[i];
  return sum / static_cast<double>(scores.size() - drop);
}

struct Target {
  double offset = 0.0;  // along the normal, local units
  double weight = 0.0;  // 0: no evidence
};

// The best offset in [-radius, radius] by agreement, with a parabola through the best
// step and its neighbours; its weight is how much it stands out of the others.
Target SearchAlongNormal(const std::vector<WorkingView>& views, const Judges& judges, const Vector3d& point,
                         const Vector3d& normal, double radius, int steps) {
  std::vector<double> score(static_cast<size_t>(steps));
  int best = -1;
  double sum = 0;
  int valid = 0;
  for (int k = 0; k < steps; ++k) {
    const double offset = -radius + 2.0 * radius * k / (steps - 1);
    score[k] = Agreement(views, judges, judges.sources, point + offset * normal, normal);
    if (!std::isfinite(score[k])) continue;
    sum += score[k];
    ++valid;
    if (best < 0 || score[k] > score[best]) best = k;
  }
  Target target;
  if (valid < steps / 2 + 1 || best < 0 || !(score[best] > 0.3)) return target;
  const double step = 2.0 * radius / (steps - 1);
  target.offset = -radius + step * best;
  if (best > 0 && best + 1 < steps && std::isfinite(score[best - 1]) && std::isfinite(score[best + 1])) {
    const double curvature = score[best - 1] - 2 * score[best] + score[best + 1];
    if (curvature < 0) target.offset += step * std::clamp(0.5 * (score[best - 1] - score[best + 1]) / curvature, -0.5, 0.5);
  }
  target.weight = std::max(0.0, score[best] - sum / valid);
  return target;
}

// r = weight (d - target): one vertex's offset against what its photos say.
struct DataCost {
  double target, weight;
  template <typename T>
  bool operator()(const T* d, T* r) const {
    r[0] = T(weight) * (d[0] - T(target));
    return true;
  }
};

// r = weight (a - b): neighbours move together.
struct EdgeCost {
  double weight;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = T(weight) * (a[0] - b[0]);
    return true;
  }
};

// Offsets per vertex that follow the targets where they have weight and the mesh's
// edges everywhere: a sparse linear least-squares problem, robust in its data terms (a
// vertex whose photos mislead it is outvoted by its neighbours).
std::vector<double> SolveOffsets(const TriangleMesh& mesh, const std::vector<Target>& targets, double radius,
                                 double smoothness, double seconds) {
  std::vector<double> offsets(targets.size(), 0.0);
  ceres::Problem problem;
  const double unit = 1.0 / radius;  // residuals in search radii
  for (size_t i = 0; i < targets.size(); ++i) {
    // A weak pull to no move keeps vertices without evidence (and whole islands of
    // them) where they are.
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DataCost, 1, 1>(new DataCost{0.0, 0.01 * unit}), nullptr,
                             &offsets[i]);
    if (targets[i].weight > 0) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<DataCost, 1, 1>(new DataCost{targets[i].offset, targets[i].weight * unit}),
          new ceres::CauchyLoss(0.5), &offsets[i]);
    }
  }
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
  const double edge_weight = std::sqrt(smoothness) * unit;
  for (const auto& [a, b] : edges) {
    if (a == b) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeCost, 1, 1, 1>(new EdgeCost{edge_weight}), nullptr,
                             &offsets[a], &offsets[b]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = 25;
  solver.max_solver_time_in_seconds = std::max(1.0, seconds);
  solver.num_threads = 2;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  for (double& d : offsets) d = std::clamp(d, -radius, radius);  // never beyond what was searched
  return offsets;
}

// Drops from `kept` every region whose move would uncover a pixel of a view's mask that
// the proxy covered: agreement in the views that face a region cannot see the silhouettes
// it draws in the views that see it edge-on (moved that way, outline vertices shrink the
// proxy inside its masks). `views[v].depth` holds the proxy before the move. Returns the
// regions dropped.
size_t RevertRegionsThatUncover(const TriangleMesh& mesh, const std::vector<Vector3d>& normals,
                                const std::vector<WorkingView>& views, const std::vector<double>& offsets,
                                const std::vector<std::tuple<int, int, int>>& region_of,
                                std::set<std::tuple<int, int, int>>& kept) {
  TriangleMesh moved = mesh;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (kept.contains(region_of[i])) moved.vertices[i] += offsets[i] * normals[i];
  }
  std::set<std::tuple<int, int, int>> uncovering;
  for (const WorkingView& view : views) {
    if (view.mask.empty()) continue;
    const cv::Mat after = RasterizeDepth(moved, view);
    cv::Mat lost(view.depth.size(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < lost.rows; ++y)
      for (int x = 0; x < lost.cols; ++x) {
        lost.at<uint8_t>(y, x) = view.mask.at<uint8_t>(y, x) && std::isfinite(view.depth.at<float>(y, x)) &&
                                 !std::isfinite(after.at<float>(y, x));
      }
    if (cv::countNonZero(lost) == 0) continue;
    cv::dilate(lost, lost, cv::Mat(), cv::Point(-1, -1), 2);  // the vertices within 2 px answer for a pixel
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      if (!kept.contains(region_of[i]) || offsets[i] == 0) continue;
      int x = 0, y = 0;
      double z = 0;
      if (PixelOf(view, mesh.vertices[i], x, y, z) && lost.at<uint8_t>(y, x)) uncovering.insert(region_of[i]);
    }
  }
  for (const auto& region : uncovering) kept.erase(region);
  return uncovering.size();
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void RefinementOptions::Check() const {
  if (!(seconds >= 0)) throw Error("refinement: seconds must be >= 0");
  if (max_image_size < 32) throw Error("refinement: max_image_size must be >= 32");
  if (!(search_share > 0 && search_share < 0.5)) throw Error("refinement: search_share must be in (0, 0.5)");
  if (levels < 1 || steps < 3 || sources < 1 || validation_every < 2) {
    throw Error("refinement: levels >= 1, steps >= 3, sources >= 1, validation_every >= 2");
  }
  if (!(smoothness >= 0) || !(region_share > 0)) throw Error("refinement: smoothness >= 0, region_share > 0");
}

std::string RefinementReport::Describe() const {
  if (!ran) return "not run";
  return StrCat(levels, levels == 1 ? " level, " : " levels, ", vertices, " vertices (", with_data,
                " with a clear best position), median move ", Fixed(100 * median_move_share, 2),
                "% of the radius; validation views' NCC ", Fixed(validation_before, 3), " -> ",
                Fixed(validation_after, 3), "; ", regions_kept, " regions kept, ", regions_reverted,
                " reverted (worse in the validation views), ", regions_uncovering,
                " reverted (they would uncover a mask); ",
                Fixed(seconds, 1), " s");
}

RefinementReport RefineProxy(Bundle& bundle, const fs::path& directory, const RefinementOptions& options) {
  options.Check();
  RefinementReport report;
  if (options.seconds == 0 || bundle.mesh.faces.empty() || bundle.views.size() < 3) return report;
  const auto start = std::chrono::steady_clock::now();
  report.ran = true;
  std::vector<WorkingView> views;
  {
    Progress progress("refinement: reading views", bundle.views.size());
    for (size_t v = 0; v < bundle.views.size(); ++v) {
      const bool validation = v % static_cast<size_t>(options.validation_every) ==
                              static_cast<size_t>(options.validation_every - 1);
      views.push_back(LoadView(bundle.views[v], directory, options.max_image_size, validation));
      progress.Advance();
    }
  }
  TriangleMesh& mesh = bundle.mesh;
  report.vertices = mesh.vertices.size();
  const double scene_radius = bundle.scene.radius > 0 ? bundle.scene.radius : 1.0;
  double radius = options.search_share * scene_radius;
  double validation_before_sum = 0, validation_after_sum = 0;
  size_t validation_count = 0;
  std::vector<double> total_move(mesh.vertices.size(), 0.0);

  for (int level = 0; level < options.levels; ++level, radius /= 3.0) {
    if (level > 0 && SecondsSince(start) > options.seconds) break;
    for (WorkingView& view : views) view.depth = RasterizeDepth(mesh, view);
    const std::vector<Vector3d> normals = VertexNormals(mesh);
    std::vector<Judges> judges(mesh.vertices.size());
    std::vector<Target> targets(mesh.vertices.size());
    {
      Progress progress(StrCat("refinement level ", level + 1, " (vertices)"), mesh.vertices.size());
      for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        judges[i] = ChooseJudges(views, mesh.vertices[i], normals[i], options.sources);
        if (judges[i].reference >= 0) {
          targets[i] = SearchAlongNormal(views, judges[i], mesh.vertices[i], normals[i], radius, options.steps);
        }
        if (i % 256 == 255) progress.Advance(256);
      }
    }
    if (level == 0) {
      report.with_data = static_cast<size_t>(std::count_if(targets.begin(), targets.end(), [](const Target& t) {
        return t.weight > 0;
      }));
    }
    const double left = std::max(1.0, options.seconds - SecondsSince(start));
    const std::vector<double> offsets = SolveOffsets(mesh, targets, radius, options.smoothness, left);

    // Regions judged by the validation views: the move stays where they agree better.
    // Regions hold about kRegionVertices vertices at least, so that a few noisy patches
    // cannot decide one.
    const double cell = std::max(options.region_share * scene_radius,
                                 std::sqrt(SurfaceArea(mesh) * kRegionVertices /
                                           static_cast<double>(std::max<size_t>(mesh.vertices.size(), 1))));
    std::map<std::tuple<int, int, int>, std::array<double, 3>> regions;  // before, after, count
    std::vector<std::tuple<int, int, int>> region_of(mesh.vertices.size());
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Vector3d& p = mesh.vertices[i];
      region_of[i] = {static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell)),
                      static_cast<int>(std::floor(p.z() / cell))};
      if (judges[i].reference < 0 || judges[i].validators.empty()) continue;
      const double before = Agreement(views, judges[i], judges[i].validators, p, normals[i]);
      const double after = Agreement(views, judges[i], judges[i].validators, p + offsets[i] * normals[i], normals[i]);
      if (!std::isfinite(before) || !std::isfinite(after)) continue;
      std::array<double, 3>& r = regions[region_of[i]];
      r[0] += before;
      r[1] += after;
      r[2] += 1;
    }
    std::set<std::tuple<int, int, int>> kept;
    size_t reverted = 0;
    for (const auto& [key, r] : regions) {
      if (r[2] >= kMinRegionSamples && r[1] > r[0]) {
        kept.insert(key);
        validation_after_sum += r[1];
      } else {
        ++reverted;
        validation_after_sum += r[0];
      }
      validation_before_sum += r[0];
      validation_count += static_cast<size_t>(r[2]);
    }
    const size_t uncovering = RevertRegionsThatUncover(mesh, normals, views, offsets, region_of, kept);
    if (level == 0) {
      report.regions_kept = kept.size();
      report.regions_reverted = reverted;
      report.regions_uncovering = uncovering;
    }
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      if (!kept.contains(region_of[i])) continue;
      mesh.vertices[i] += offsets[i] * normals[i];
      total_move[i] += offsets[i];
    }
    report.levels = level + 1;
  }
  if (!mesh.normals.empty()) mesh.normals = VertexNormals(mesh);
  if (validation_count > 0) {
    // Per level, summed: reported as the mean over every validation sample.
    report.validation_before = validation_before_sum / static_cast<double>(validation_count);
    report.validation_after = validation_after_sum / static_cast<double>(validation_count);
  }
  std::vector<double> moved;
  for (const double m : total_move) {
    if (m != 0) moved.push_back(std::abs(m) / scene_radius);
  }
  if (!moved.empty()) {
    std::nth_element(moved.begin(), moved.begin() + static_cast<std::ptrdiff_t>(moved.size() / 2), moved.end());
    report.median_move_share = moved[moved.size() / 2];
  }
  report.seconds = SecondsSince(start);
  return report;
}

}  // namespace ulr
