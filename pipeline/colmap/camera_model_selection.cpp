#include "pipeline/colmap/camera_model_selection.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {
namespace fs = std::filesystem;

double ObservationError(const ColmapModel& model, const ColmapPoint3D& point, const ColmapTrackElement& t) {
  const ColmapImage& image = model.images.at(t.image_id);
  const Eigen::Vector3d x = image.CamFromWorld() * point.xyz;
  if (!(x.z() > 0)) return std::numeric_limits<double>::infinity();
  return (ImageFromCamera(model.cameras.at(image.camera_id).intrinsics, x) - image.points2D.at(t.point2D_idx).xy)
      .norm();
}

double ReprojectionRms(const ColmapModel& model) {
  double sum = 0.0;
  size_t count = 0;
  for (const auto& [id, point] : model.points3D) {
    for (const ColmapTrackElement& t : point.track) {
      const double error = ObservationError(model, point, t);
      if (!std::isfinite(error)) continue;
      sum += error * error;
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

ColmapModel AdjustBundle(const ColmapModel& model, const ColmapInstallation& colmap, const fs::path& in,
                         const fs::path& out, const fs::path& log, bool refine_principal_point) {
  fs::remove_all(in);
  fs::remove_all(out);
  fs::create_directories(out);
  WriteColmapBinary(model, in);
  RunColmap(colmap, "bundle_adjuster",
            {"--input_path", in.string(), "--output_path", out.string(), "--BundleAdjustment.refine_principal_point",
             refine_principal_point ? "1" : "0", "--BundleAdjustment.max_num_iterations", "100"},
            log);
  return ReadColmapModel(out);
}

CameraIntrinsics PromoteIntrinsics(const CameraIntrinsics& c) {
  CameraIntrinsics out = c;
  const std::vector<double>& p = c.params;
  if (c.model == CameraModelId::kSimpleRadial) {
    out.model = CameraModelId::kOpenCV;  // fx fy cx cy k1 k2 p1 p2
    out.params = {p[0], p[0], p[1], p[2], p[3], 0.0, 0.0, 0.0};
  } else if (c.model == CameraModelId::kOpenCV) {
    out.model = CameraModelId::kFullOpenCV;  // ... k3 k4 k5 k6
    out.params.insert(out.params.end(), {0.0, 0.0, 0.0, 0.0});
  } else {
    throw Error(StrCat("no richer camera model than ", CameraModelName(c.model), " is tried"));
  }
  return out;
}

bool IntrinsicsArePhysical(const CameraIntrinsics& c, std::string* why) {
  const double w = c.width, h = c.height;
  const double dx = PrincipalX(c) - 0.5 * w, dy = PrincipalY(c) - 0.5 * h;
  if (std::abs(dx) > 0.05 * w || std::abs(dy) > 0.05 * h) {
    char point[64];
    std::snprintf(point, sizeof point, "(%.1f, %.1f)", PrincipalX(c), PrincipalY(c));
    *why = StrCat("principal point ", point, " is off centre by more than 5%");
    return false;
  }
  if (std::abs(FocalX(c) / FocalY(c) - 1.0) > 0.02) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.4f", FocalX(c) / FocalY(c));
    *why = StrCat("fx/fy = ", ratio, ": pixels are not that far from square");
    return false;
  }
  // Along the direction to the farthest corner, the distorted radius must grow with
  // the ideal one; a fold means the polynomial fits noise outside the data.
  const Eigen::Vector2d corner((w - PrincipalX(c)) / FocalX(c), (h - PrincipalY(c)) / FocalY(c));
  const Eigen::Vector2d far = corner.cwiseAbs().cwiseMax(Eigen::Vector2d(PrincipalX(c) / FocalX(c),
                                                                          PrincipalY(c) / FocalY(c)));
  double previous = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double r = DistortNormalized(c, far * (1.15 * i / 100.0)).norm();
    if (!(r > previous)) {
      *why = "the distortion folds back before the image corners";
      return false;
    }
    previous = r;
  }
  return true;
}

std::string CameraModelChoice::Reason() const {
  std::string s = model + ":";
  for (const CameraModelTrial& t : trials) {
    s += StrCat(" ", t.model, " ", Fixed(t.rms_px, 4), " px RMS", t.note.empty() ? "" : " (" + t.note + ")", ";");
  }
  if (!s.empty() && s.back() == ';') s.pop_back();
  return s;
}

CameraModelChoice SelectCameraModel(ColmapModel& model, const ColmapInstallation& colmap,
                                    const fs::path& workspace, double min_gain) {
  CameraModelChoice choice;
  if (model.cameras.empty()) throw Error("camera model selection: the model has no cameras");
  choice.model = std::string(CameraModelName(model.cameras.begin()->second.intrinsics.model));
  choice.trials.push_back({choice.model, ReprojectionRms(model), true, "COLMAP's estimate"});
  while (true) {
    const CameraModelId current = model.cameras.begin()->second.intrinsics.model;
    if (current != CameraModelId::kSimpleRadial && current != CameraModelId::kOpenCV) break;
    ColmapModel candidate = model;
    for (auto& [id, camera] : candidate.cameras) camera.intrinsics = PromoteIntrinsics(camera.intrinsics);
    const std::string name(CameraModelName(candidate.cameras.begin()->second.intrinsics.model));
    fs::remove_all(workspace / ("intrinsics_" + name));
    candidate = AdjustBundle(candidate, colmap, workspace / ("intrinsics_" + name) / "start",
                             workspace / ("intrinsics_" + name) / "refined",
                             workspace / ("bundle_adjuster_" + name + ".log"), true);
    CameraModelTrial trial{name, ReprojectionRms(candidate), false, ""};
    const double previous = choice.trials.back().rms_px;
    std::string why;
    bool physical = true;
    for (const auto& [id, camera] : candidate.cameras) physical = physical && IntrinsicsArePhysical(camera.intrinsics, &why);
    if (!physical) {
      trial.note = "rejected: " + why;
    } else if (!(trial.rms_px < (1.0 - min_gain) * previous)) {
      trial.note = StrCat("rejected: lowers the error by only ", Fixed(100.0 * (1.0 - trial.rms_px / previous), 1),
                          "%");
    } else {
      trial.accepted = true;
      trial.note = StrCat("kept: ", Fixed(100.0 * (1.0 - trial.rms_px / previous), 1), "% lower");
    }
    choice.trials.push_back(trial);
    if (!trial.accepted) break;
    model = std::move(candidate);
    choice.model = name;
  }
  return choice;
}

}  // namespace ulr
