#include "pipeline/appearance/appearance_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>

#include <ceres/ceres.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/statistics.h"
#include "io/image/image.h"
#include "pipeline/progress.h"
#include "render/lumigraph/surface_maps.h"

namespace ulr {
namespace fs = std::filesystem;

const char* AppearanceModelName(AppearanceModel model) {
  switch (model) {
    case AppearanceModel::kExposure: return "exposure";
    case AppearanceModel::kWhiteBalance: return "white-balance";
    case AppearanceModel::kNone: break;
  }
  return "none";
}

void AppearanceFitOptions::Check() const {
  if (max_image_size < 16) throw Error("appearance: max_image_size must be at least 16");
  if (edge_px < 0 || edge_px > 64) throw Error("appearance: edge_px must be 0..64");
  if (!(max_encoded > 0.0 && max_encoded <= 1.0)) throw Error("appearance: max_encoded must be in (0, 1]");
  if (!(min_facing >= 0.0 && min_facing < 1.0)) throw Error("appearance: min_facing must be in [0, 1)");
  if (!(max_pair_angle_deg > 0.0 && max_pair_angle_deg <= 180.0)) {
    throw Error("appearance: max_pair_angle_deg must be in (0, 180]");
  }
  if (!(min_linear >= 0.0 && min_linear < 1.0)) throw Error("appearance: min_linear must be in [0, 1)");
  if (!(peak_half_width > 0.0 && peak_half_width <= 1.0)) throw Error("appearance: peak_half_width must be in (0, 1]");
  if (min_pair_pixels < 1) throw Error("appearance: min_pair_pixels must be at least 1");
}

std::string AppearanceFit::Describe() const {
  if (model == AppearanceModel::kNone && pairs == 0) return "none (the photos as taken)";
  if (model == AppearanceModel::kNone) {
    return StrCat("none (the photos as taken; disagreement ", Fixed(100.0 * rms_before, 2), "% RMS over ", pairs,
                  " pairs of views)");
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(0.0);
  for (const Eigen::Vector3d& g : gains) {
    lo = lo.cwiseMin(g);
    hi = hi.cwiseMax(g);
  }
  return StrCat(AppearanceModelName(model), ": gains R ", Fixed(lo.x(), 3), "..", Fixed(hi.x(), 3), ", G ",
                Fixed(lo.y(), 3), "..", Fixed(hi.y(), 3), ", B ", Fixed(lo.z(), 3), "..", Fixed(hi.z(), 3),
                "; disagreement ", Fixed(100.0 * rms_before, 2), "% -> ", Fixed(100.0 * rms_after, 2), "% RMS over ",
                pairs, " pairs of ", views, " views");
}

namespace {

// sRGB decoding of 8-bit values by table, the rest by formula.
class SrgbDecoder {
 public:
  SrgbDecoder() {
    for (int k = 0; k < 256; ++k) table_[k] = SrgbToLinear(static_cast<float>(k) / 255.0f);
  }
  float operator()(float encoded) const {
    const float scaled = encoded * 255.0f;
    const float nearest = std::round(scaled);
    if (std::abs(scaled - nearest) < 1e-3f && nearest >= 0.0f && nearest <= 255.0f) {
      return table_[static_cast<int>(nearest)];
    }
    return SrgbToLinear(encoded);
  }

 private:
  std::array<float, 256> table_{};
};

// One view as the comparison sees it, at the size compared.
struct ViewSamples {
  PinholeCamera camera;
  Rigid3 cam_from_gpu;           // the surface maps' frame
  Eigen::Vector3d eye;           // camera centre, same frame
  std::vector<Eigen::Vector3f> colour;  // linear RGB per pixel
  std::vector<float> distance;   // from the eye to the proxy per pixel; +inf where none
  cv::Mat usable;                // CV_8U, 255 where a pixel's colour is the surface's own
};

// The view's photo at the compared size in linear light, and where its colour is the
// object's (inside the mask) and measured (no channel clipped). Decoded before it is
// shrunk, so that a shrunk pixel is the mean of the light its pixels saw; a shrunk pixel
// is usable only where all of its pixels were. Thread-safe.
ViewSamples ReadViewPhoto(const BundleView& view, const fs::path& directory, const Eigen::Vector3d& origin,
                          const AppearanceFitOptions& options, const SrgbDecoder& decode) {
  const Image photo = ReadImage(directory / view.image);
  const Image mask = view.mask.empty() ? Image() : ReadImage(directory / view.mask);
  Image linear(photo.width, photo.height, 3, 0.0f);
  Image usable(photo.width, photo.height, 1, 0.0f);
  for (int y = 0; y < photo.height; ++y) {
    for (int x = 0; x < photo.width; ++x) {
      bool clipped = false;
      for (int c = 0; c < 3; ++c) {
        const float encoded = photo.at(x, y, std::min(c, photo.channels - 1));
        clipped |= encoded >= options.max_encoded;
        linear.at(x, y, c) = decode(encoded);
      }
      const bool inside = mask.empty() || mask.at(x, y, 0) > 0.5f;
      usable.at(x, y, 0) = inside && !clipped ? 1.0f : 0.0f;
    }
  }
  ViewSamples out;
  out.camera = view.camera;
  const int longest = std::max(photo.width, photo.height);
  if (longest > options.max_image_size) {
    out.camera = ScaledCamera(view.camera, static_cast<double>(options.max_image_size) / longest);
    linear = ResizeImage(linear, out.camera.width, out.camera.height);
    usable = ResizeImage(usable, out.camera.width, out.camera.height);
  }
  out.cam_from_gpu = CamFromLocal(view.cam_from_local, origin);
  out.eye = CameraCenter(out.cam_from_gpu);
  out.colour.resize(static_cast<size_t>(linear.width) * linear.height);
  out.usable = cv::Mat(linear.height, linear.width, CV_8U, cv::Scalar(0));
  for (int y = 0; y < linear.height; ++y) {
    for (int x = 0; x < linear.width; ++x) {
      out.colour[static_cast<size_t>(y) * linear.width + x] =
          Eigen::Vector3f(linear.at(x, y, 0), linear.at(x, y, 1), linear.at(x, y, 2));
      // The filter rings a little round an edge: "all of its pixels" within that.
      out.usable.at<uint8_t>(y, x) = usable.at(x, y, 0) >= 0.99f ? 255 : 0;
    }
  }
  return out;
}

// Where the view sees the proxy (its surface map), and of the usable pixels only those
// at least `edge_px` from anything else: the mask's edge, the proxy's silhouette, a
// depth step, where a pixel mixes two surfaces.
void SeeProxy(const SurfaceMap& map, const AppearanceFitOptions& options, ViewSamples& view) {
  const int w = map.width, h = map.height;
  view.distance.assign(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
  const Eigen::Vector3f eye = view.eye.cast<float>();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (map.Covered(x, y)) {
        view.distance[i] = (map.position[i].head<3>() - eye).norm();
      } else {
        view.usable.at<uint8_t>(y, x) = 0;
      }
    }
  }
  // A depth step between neighbours: more than 2% of the depth from one pixel to the next.
  const std::vector<float>& depth = view.distance;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (x + dx >= w || y + dy >= h) continue;
        const size_t j = static_cast<size_t>(y + dy) * w + x + dx;
        if (!(std::abs(depth[i] - depth[j]) <= 0.02f * std::min(depth[i], depth[j]))) {
          view.usable.at<uint8_t>(y, x) = 0;
          view.usable.at<uint8_t>(y + dy, x + dx) = 0;
        }
      }
    }
  }
  if (options.edge_px > 0) {
    const int side = 2 * options.edge_px + 1;
    cv::erode(view.usable, view.usable, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)),
              cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
}

// View b's linear colour at a surface point seen by view a, if b sees the point there as
// well (the proxy's nearest surface, usable pixels under the bilinear footprint).
bool SampleOtherView(const ViewSamples& b, const Eigen::Vector3d& point, Eigen::Vector3f& colour) {
  const Eigen::Vector3d in_camera = b.cam_from_gpu * point;
  if (!(in_camera.z() > 0.0)) return false;
  const Eigen::Vector2d pixel = b.camera.Project(in_camera);
  const double x = pixel.x() - 0.5, y = pixel.y() - 0.5;  // pixel centres at +0.5
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= b.camera.width || y0 + 1 >= b.camera.height) return false;
  const double distance = (point - b.eye).norm();
  const int nx = static_cast<int>(std::lround(x)), ny = static_cast<int>(std::lround(y));
  const float seen = b.distance[static_cast<size_t>(ny) * b.camera.width + nx];
  if (!(std::abs(seen - distance) <= 0.01 * distance)) return false;  // occluded, or off the proxy
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  colour.setZero();
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      if (!b.usable.at<uint8_t>(y0 + dy, x0 + dx)) return false;
      const float weight = (dx ? fx : 1.0f - fx) * (dy ? fy : 1.0f - fy);
      colour += weight * b.colour[static_cast<size_t>(y0 + dy) * b.camera.width + x0 + dx];
    }
  }
  return true;
}

// Where values are densest: mean shift from the median, in windows of shrinking
// half-widths.
double ModeOf(const std::vector<double>& values) {
  double mode = Median(values);
  for (const double half_width : {0.1, 0.05, 0.02, 0.01}) {
    for (int iteration = 0; iteration < 50; ++iteration) {
      double sum = 0.0;
      size_t count = 0;
      for (const double v : values) {
        if (std::abs(v - mode) <= half_width) {
          sum += v;
          ++count;
        }
      }
      if (count == 0) break;
      const double next = sum / static_cast<double>(count);
      const bool settled = std::abs(next - mode) < 1e-6;
      mode = next;
      if (settled) break;
    }
  }
  return mode;
}

// A usable pixel of one view, as every comparison with it needs it.
struct SurfacePixel {
  Eigen::Vector3d point;    // the proxy's, surface maps' frame
  Eigen::Vector3d normal;   // unit
  Eigen::Vector3f colour;   // linear
};

// View a's usable pixels bright enough to compare and facing its camera, found once for
// all its pairs.
std::vector<SurfacePixel> UsableSurfacePixels(const SurfaceMap& map, const ViewSamples& view,
                                              const AppearanceFitOptions& options) {
  std::vector<SurfacePixel> out;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (!view.usable.at<uint8_t>(y, x)) continue;
      const size_t i = static_cast<size_t>(y) * map.width + x;
      if (!(view.colour[i].mean() > options.min_linear)) continue;
      const Eigen::Vector3d point = map.position[i].head<3>().cast<double>();
      const Eigen::Vector3d normal = map.normal[i].head<3>().cast<double>().normalized();
      if (std::abs(normal.dot((view.eye - point).normalized())) < options.min_facing) continue;
      out.push_back({point, normal, view.colour[i]});
    }
  }
  return out;
}

// Views a and b over the surface both see: per pixel of a found in b, the log ratio of
// their colours. Surface whose look does not change between the views (a matte patina,
// stone) gives one sharp peak there, at the ratio of the views' gains; gloss spreads
// out round it, since its reflections change with the view. The pair's ratio is that of
// the colours summed over the peak's pixels: a sum over many points keeps its value
// however differently the two views blur the texture, where one pixel's ratio does not.
std::optional<ViewPairRatio> ComparePair(const std::vector<SurfacePixel>& pixels_a, const ViewSamples& b,
                                         const AppearanceFitOptions& options) {
  std::vector<Eigen::Vector3f> colour_a, colour_b;
  std::vector<double> log_ratio;
  for (const SurfacePixel& p : pixels_a) {
    if (std::abs(p.normal.dot((b.eye - p.point).normalized())) < options.min_facing) continue;
    Eigen::Vector3f seen_b;
    if (!SampleOtherView(b, p.point, seen_b)) continue;
    const float mean_b = seen_b.mean();
    if (!(mean_b > options.min_linear)) continue;
    colour_a.push_back(p.colour);
    colour_b.push_back(seen_b);
    log_ratio.push_back(std::log(p.colour.mean() / mean_b));
  }
  if (log_ratio.size() < static_cast<size_t>(options.min_pair_pixels)) return std::nullopt;
  const double mode = ModeOf(log_ratio);
  Eigen::Vector3d sum_a = Eigen::Vector3d::Zero(), sum_b = Eigen::Vector3d::Zero();
  ViewPairRatio pair;
  for (size_t k = 0; k < log_ratio.size(); ++k) {
    if (!(std::abs(log_ratio[k] - mode) <= options.peak_half_width)) continue;
    sum_a += colour_a[k].cast<double>();
    sum_b += colour_b[k].cast<double>();
    ++pair.pixels;
  }
  if (pair.pixels < static_cast<uint32_t>(options.min_pair_pixels)) return std::nullopt;
  pair.log_ratio = (sum_a.array().log() - sum_b.array().log()).matrix();
  return pair;
}

// log colour a - log gain a = log colour b - log gain b (one gain, or one per channel).
template <int kGains>
struct PairAgreement {
  Eigen::Vector3d difference;  // log colour a - log colour b
  template <typename T>
  bool operator()(const T* log_gain_a, const T* log_gain_b, T* residual) const {
    for (int c = 0; c < 3; ++c) {
      const int k = kGains == 1 ? 0 : c;
      residual[c] = T(difference[c]) - log_gain_a[k] + log_gain_b[k];
    }
    return true;
  }
};

// Holds a log-gain near 0 with a weight far below one pair's: only what the pairs leave
// free (the common gauge, a view no pair reaches) is decided by it.
template <int kGains>
struct WeakPrior {
  template <typename T>
  bool operator()(const T* log_gain, T* residual) const {
    for (int k = 0; k < kGains; ++k) residual[k] = T(1e-3) * log_gain[k];
    return true;
  }
};

// The pairs' residuals under `log_gain` (the gains photos were taken with, in log).
std::vector<double> Residuals(const std::vector<ViewPairRatio>& pairs, const std::vector<Eigen::Vector3d>& log_gain) {
  std::vector<double> out;
  for (const ViewPairRatio& p : pairs) {
    const Eigen::Vector3d r = p.log_ratio - log_gain[p.a] + log_gain[p.b];
    for (int c = 0; c < 3; ++c) out.push_back(r[c]);
  }
  return out;
}

// The RMS (log) of the pairs' disagreement once each photo is multiplied by its gain.
double RmsDisagreement(const std::vector<ViewPairRatio>& pairs, const std::vector<Eigen::Vector3d>& gains) {
  std::vector<Eigen::Vector3d> log_gain;
  for (const Eigen::Vector3d& g : gains) log_gain.push_back(-g.array().log().matrix());
  const std::vector<double> r = Residuals(pairs, log_gain);
  double squared = 0.0;
  for (const double x : r) squared += x * x;
  return r.empty() ? 0.0 : std::sqrt(squared / static_cast<double>(r.size()));
}

double MedianAbs(std::vector<double> values) {
  for (double& v : values) v = std::abs(v);
  return Median(std::move(values));
}

constexpr double kCauchyTuning = 2.3849;

template <int kGains>
void SolveLogGains(const std::vector<ViewPairRatio>& pairs, double loss_scale, std::vector<Eigen::Vector3d>& log_gain) {
  ceres::Problem problem;
  for (const ViewPairRatio& p : pairs) {
    auto* cost = new ceres::AutoDiffCostFunction<PairAgreement<kGains>, 3, kGains, kGains>(
        new PairAgreement<kGains>{p.log_ratio});
    problem.AddResidualBlock(cost, loss_scale > 0.0 ? new ceres::CauchyLoss(loss_scale) : nullptr,
                             log_gain[p.a].data(), log_gain[p.b].data());
  }
  for (Eigen::Vector3d& g : log_gain) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<WeakPrior<kGains>, kGains, kGains>(new WeakPrior<kGains>),
                             nullptr, g.data());
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = 100;
  solver.num_threads = 2;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (!summary.IsSolutionUsable()) throw Error(StrCat("appearance: the fit failed: ", summary.message));
  if (kGains == 1) {
    for (Eigen::Vector3d& g : log_gain) g = Eigen::Vector3d::Constant(g[0]);
  }
}

}  // namespace

std::vector<ViewPairRatio> MeasureViewPairs(const Bundle& bundle, const fs::path& directory,
                                            const AppearanceFitOptions& options) {
  options.Check();
  std::vector<ViewPairRatio> out;
  if (bundle.views.size() < 2) return out;
  SurfaceMapRenderer renderer(bundle.mesh, bundle.scene);
  const SrgbDecoder decode;
  std::vector<ViewSamples> views(bundle.views.size());
  std::vector<Eigen::Vector3d> direction;  // from the scene's centre to each camera
  {
    Progress progress("appearance: photos read", bundle.views.size());
    std::mutex mutex;
    std::exception_ptr failure;  // an unreadable photo, an interrupt: thrown here, not in a worker
    cv::parallel_for_(cv::Range(0, static_cast<int>(views.size())), [&](const cv::Range& range) {
      for (int v = range.start; v < range.end; ++v) {
        try {
          views[v] = ReadViewPhoto(bundle.views[v], directory, renderer.origin(), options, decode);
          const std::lock_guard lock(mutex);
          progress.Advance();
        } catch (...) {
          const std::lock_guard lock(mutex);
          if (!failure) failure = std::current_exception();
          return;
        }
      }
    });
    if (failure) std::rethrow_exception(failure);
  }
  SurfaceMap map;
  for (size_t v = 0; v < views.size(); ++v) {
    map = renderer.Render(views[v].camera, bundle.views[v].cam_from_local);
    SeeProxy(map, options, views[v]);
    direction.push_back((CameraCenter(bundle.views[v].cam_from_local) - bundle.scene.center).normalized());
  }
  const double min_cos = std::cos(options.max_pair_angle_deg * std::numbers::pi / 180.0);
  Progress progress("appearance: pairs of views", bundle.views.size());
  for (size_t a = 0; a < views.size(); ++a) {
    map = renderer.Render(views[a].camera, bundle.views[a].cam_from_local);
    const std::vector<SurfacePixel> pixels = UsableSurfacePixels(map, views[a], options);
    std::vector<size_t> near;
    for (size_t b = a + 1; b < views.size(); ++b) {
      if (direction[a].dot(direction[b]) >= min_cos) near.push_back(b);
    }
    std::vector<std::optional<ViewPairRatio>> compared(near.size());
    cv::parallel_for_(cv::Range(0, static_cast<int>(near.size())), [&](const cv::Range& range) {
      for (int k = range.start; k < range.end; ++k) compared[k] = ComparePair(pixels, views[near[k]], options);
    });
    for (size_t k = 0; k < near.size(); ++k) {
      if (!compared[k]) continue;
      compared[k]->a = static_cast<uint32_t>(a);
      compared[k]->b = static_cast<uint32_t>(near[k]);
      out.push_back(*compared[k]);
    }
    progress.Advance();
  }
  return out;
}

AppearanceFit FitAppearance(const std::vector<ViewPairRatio>& measured, size_t view_count, AppearanceModel model) {
  AppearanceFit fit;
  fit.model = model;
  fit.gains.assign(view_count, Eigen::Vector3d::Ones());
  std::vector<bool> fitted(view_count, false);
  fit.pairs = measured.size();
  for (const ViewPairRatio& p : measured) fitted[p.a] = fitted[p.b] = true;
  for (const bool f : fitted) fit.views += f ? 1 : 0;
  fit.rms_before = RmsDisagreement(measured, fit.gains);
  fit.rms_after = fit.rms_before;
  if (model == AppearanceModel::kNone) return fit;
  if (fit.pairs < kMinAppearancePairs) {
    throw Error(StrCat("appearance: only ", fit.pairs, " pairs of photos close in angle see enough of the ",
                       "proxy alike (need ", kMinAppearancePairs, ")"));
  }
  std::vector<Eigen::Vector3d> log_gain(view_count, Eigen::Vector3d::Zero());
  const auto solve = [&](double scale) {
    if (model == AppearanceModel::kExposure) {
      SolveLogGains<1>(measured, scale, log_gain);
    } else {
      SolveLogGains<3>(measured, scale, log_gain);
    }
  };
  // Least squares first, for the residuals' scale (the median absolute residual as a
  // standard deviation); then robustly from there, the Cauchy loss at the scale that
  // keeps 95% of least squares' efficiency for normal residuals.
  solve(0.0);
  fit.loss_scale = std::max(kCauchyTuning * 1.4826 * MedianAbs(Residuals(measured, log_gain)), 1e-4);
  solve(fit.loss_scale);

  // The gauge: the fitted views' mean log-gain 0 per channel; the gain that brings each
  // photo to the agreed colour undoes the one it was taken with.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t v = 0; v < view_count; ++v) {
    if (!fitted[v]) continue;
    mean += log_gain[v];
    ++n;
  }
  mean /= std::max(n, 1);
  for (size_t v = 0; v < view_count; ++v) {
    if (!fitted[v]) continue;
    // Channel by channel in scalar code (a vectorized exp may round one lane otherwise):
    // an exposure's three gains are then equal to the bit.
    for (int c = 0; c < 3; ++c) fit.gains[v][c] = std::exp(mean[c] - log_gain[v][c]);
  }
  fit.rms_after = RmsDisagreement(measured, fit.gains);
  return fit;
}

}  // namespace ulr
