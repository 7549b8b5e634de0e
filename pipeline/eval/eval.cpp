#include "pipeline/eval/eval.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/core/atomic_directory.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/paths.h"
#include "pipeline/progress.h"
#include "pipeline/show/render_command.h"
#include "pipeline/eval/reference_views.h"
#include "pipeline/eval/scoring.h"
#include "pipeline/show/view_cameras.h"
#include "render/context/headless_context.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// Whether `file` holds an earlier `ulr eval` report: the only file --force replaces.
bool IsEvalReport(const fs::path& file) {
  std::ifstream in(file);
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  return report.is_object() && ((report.contains("mean_psnr_db") && report.contains("views")) ||
                                 (report.contains("poses") && report.contains("depth")));
}

// The outputs checked before anything renders: none inside an input (the bundle, the
// reference views), and no existing file replaced unless --force and it is an earlier
// report (a wrong --json must not overwrite a bundle.json or a user's file).
void CheckEvalOutputs(const EvalOptions& options) {
  ThrowIfMisplaced({{"--pictures", options.pictures}, {"--json", options.json}},
                   {{"the bundle", options.bundle}, {"the reference views", options.reference}});
  if (options.json.empty()) return;
  std::error_code ec;
  const fs::file_status status = fs::status(options.json, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_regular_file(status)) ThrowIn(options.json, "--json names something that is not a file");
  if (!options.force) ThrowIn(options.json, "already exists; pass --force to replace an earlier eval report");
  if (!IsEvalReport(options.json)) {
    ThrowIn(options.json, "is not an earlier `ulr eval` report (no mean_psnr_db and views): not replaced, even with --force");
  }
}

}  // namespace

void EvalOptions::Check() const {
  if (bundle.empty()) throw Error("eval: a bundle is required");
  blend.Check();
  load.Check();
  if (!align_to.empty() && reference.empty()) {
    throw Error("eval: --align-to needs --reference (held-out views are in the bundle's frame)");
  }
}

EvalReport RunEval(const EvalOptions& options) {
  options.Check();
  CheckEvalOutputs(options);
  const Bundle bundle = ReadBundle(options.bundle);
  EvalReport report;
  if (!options.align_to.empty()) {
    const PoseComparison alignment = ComparePoses(ReadCameraPoses(options.bundle).cam_from_world,
                                                  ReadCameraPoses(options.align_to).cam_from_world);
    report.reference_from_bundle = alignment.reference_from_model;
    report.aligned_cameras = alignment.views.size();
  }
  const std::vector<LoadedReference> references = LoadReferences(
      ReferenceViews(options.bundle, options.reference, bundle, report.reference_from_bundle ? &*report.reference_from_bundle : nullptr));
  std::unique_ptr<AtomicDirectory> pictures;
  if (!options.pictures.empty()) {
    pictures = std::make_unique<AtomicDirectory>(options.pictures,
                                                 AtomicDirectoryOptions{options.force, {"eval.json"}});
  }
  HeadlessContext context;
  LumigraphRenderer renderer(bundle, options.bundle, options.load);

  report.mode = BlendModeName(options.blend.mode);
  report.alpha = options.blend.alpha > 0 ? options.blend.alpha : renderer.auto_alpha();
  report.occlusion = options.blend.occlusion;
  report.texture_size = renderer.texture_size();
  report.view_count = bundle.views.size();
  report.selection_tile = options.blend.mode == BlendMode::kDiffuse ? 0 : options.blend.selection_tile;
  report.max_dropped_weight = options.blend.max_dropped_weight;
  report.gl_description = context.Description();
  Progress progress("eval: views", references.size());
  for (const LoadedReference& r : references) {
    const TimedRender drawn = RenderTimed(renderer, r.camera.camera, r.camera.cam_from_local, options.blend);
    const LumigraphRenderer::SelectionStats selection = renderer.LastSelectionStats();
    report.views.push_back({r.camera.name, ScoreRender(r, drawn.linear_rgba), drawn.ms, drawn.gpu_ms, drawn.readback_ms,
                            selection.cpu_ms, selection.mean_views, selection.fallback_share,
                            r.mask.empty() ? -1.0 : MaskCoverage(drawn.linear_rgba, r.mask),
                            ScoreMatchedRender(r, drawn.linear_rgba)});
    if (pictures) {
      const Image rendered = EncodeSrgb(drawn.linear_rgba);
      const Image heat = ErrorHeatMap(r.image, rendered);
      WriteImage(pictures->staging() / (r.camera.name + ".png"), SideBySide({&r.image, &rendered, &heat}));
    }
    progress.Advance();
  }
  for (const ViewScore& v : report.views) {
    report.mean_psnr_db += v.scores.psnr_db;
    report.mean_psnr_matched_db += v.matched.psnr_db;
    report.mean_ssim += v.scores.ssim;
    report.ms_per_frame += v.ms;
    report.gpu_ms_per_frame += v.gpu_ms;
    report.readback_ms_per_frame += v.readback_ms;
    report.selection_ms_per_frame += v.selection_ms;
    report.views_per_tile += v.views_per_tile;
    report.fallback_share += v.fallback_share;
    if (v.coverage >= 0) report.min_coverage = report.min_coverage < 0 ? v.coverage : std::min(report.min_coverage, v.coverage);
  }
  const double n = static_cast<double>(report.views.size());
  report.mean_psnr_db /= n;
  report.mean_psnr_matched_db /= n;
  report.mean_ssim /= n;
  report.ms_per_frame /= n;
  report.gpu_ms_per_frame /= n;
  report.readback_ms_per_frame /= n;
  report.selection_ms_per_frame /= n;
  report.views_per_tile /= n;
  report.fallback_share /= n;
  if (pictures) {
    WriteFileAtomically(pictures->staging() / "eval.json", EvalReportJson(report) + "\n");
    pictures->Commit();
  }
  if (!options.json.empty()) {
    WriteFileAtomically(options.json, EvalReportJson(report) + "\n");
  }
  return report;
}

std::string EvalReportJson(const EvalReport& report) {
  nlohmann::ordered_json views = nlohmann::ordered_json::array();
  for (const ViewScore& v : report.views) {
    views.push_back({{"name", v.name},
                     {"psnr_db", v.scores.psnr_db},
                     {"psnr_matched_db", v.matched.psnr_db},
                     {"matched_gain", {v.matched.gain.x(), v.matched.gain.y(), v.matched.gain.z()}},
                     {"ssim", v.scores.ssim},
                     {"mask_fraction", v.scores.mask_fraction},
                     {"mask_coverage", v.coverage >= 0 ? nlohmann::ordered_json(v.coverage) : nlohmann::ordered_json()},
                     {"ms", v.ms},
                     {"gpu_ms", v.gpu_ms},
                     {"readback_ms", v.readback_ms},
                     {"selection_ms", v.selection_ms},
                     {"views_per_tile", v.views_per_tile},
                     {"fallback_share", v.fallback_share}});
  }
  nlohmann::ordered_json json{{"mode", report.mode},
                              {"alpha", report.alpha},
                              {"occlusion", report.occlusion},
                              {"texture_size", report.texture_size},
                              {"mean_psnr_db", report.mean_psnr_db},
                              {"mean_psnr_matched_db", report.mean_psnr_matched_db},
                              {"mean_ssim", report.mean_ssim},
                              {"ms_per_frame", report.ms_per_frame},
                              {"gpu_ms_per_frame", report.gpu_ms_per_frame},
                              {"readback_ms_per_frame", report.readback_ms_per_frame},
                              {"selection_ms_per_frame", report.selection_ms_per_frame},
                              {"views", report.view_count},
                              {"selection_tile", report.selection_tile},
                              {"max_dropped_weight", report.max_dropped_weight},
                              {"views_per_tile", report.views_per_tile},
                              {"fallback_share", report.fallback_share},
                              {"min_mask_coverage", report.min_coverage >= 0
                                                        ? nlohmann::ordered_json(report.min_coverage)
                                                        : nlohmann::ordered_json()},
                              {"opengl", report.gl_description}};
  if (report.reference_from_bundle) {
    json["alignment"] = {{"cameras", report.aligned_cameras}, {"scale", report.reference_from_bundle->scale}};
  }
  json["views"] = views;
  return json.dump(2);
}

std::string FormatEvalReport(const EvalReport& report) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << "mode " << report.mode << ", alpha " << report.alpha << ", occlusion "
      << (report.occlusion ? "on" : "off") << ", textures " << report.texture_size << " px\n";
  if (report.reference_from_bundle) {
    out << "reference aligned through " << report.aligned_cameras << " cameras (scale "
        << std::setprecision(6) << report.reference_from_bundle->scale << std::setprecision(2) << ")\n";
  }
  for (const ViewScore& v : report.views) {
    out << "  " << v.name << "  PSNR " << v.scores.psnr_db << " dB  SSIM ";
    out.precision(4);
    out << v.scores.ssim;
    out.precision(2);
    out << "  " << v.ms << " ms";
    if (v.coverage >= 0) out << "  mask covered " << 100 * v.coverage << "%";
    out << "\n";
  }
  out << "mean  PSNR " << report.mean_psnr_db << " dB  SSIM ";
  out.precision(4);
  out << report.mean_ssim;
  out.precision(2);
  out << "  " << report.ms_per_frame << " ms/frame (" << report.views.size() << " views; GPU "
      << report.gpu_ms_per_frame << " ms, readback " << report.readback_ms_per_frame << " ms";
  if (report.selection_tile > 0) {
    out << "; selection " << report.selection_ms_per_frame << " ms, " << report.views_per_tile << " of "
        << report.view_count << " views per " << report.selection_tile << " px tile within "
        << report.max_dropped_weight << " of the weight, " << 100.0 * report.fallback_share
        << "% of pixels fell back to every view";
  }
  out << ")\n";
  out << "matched PSNR " << report.mean_psnr_matched_db
      << " dB (each view's own exposure and white balance fitted on half its mask, scored on the other half)\n";
  // The proxy's reach: where it misses the object, no photo can be blended.
  if (report.min_coverage >= 0) out << "proxy covers at least " << 100 * report.min_coverage << "% of each view's mask\n";
  return out.str();
}

GeometryComparison CompareGeometry(const fs::path& bundle, const fs::path& reference, const fs::path& views) {
  const CameraPoses model = ReadCameraPoses(bundle);
  const CameraPoses truth = ReadCameraPoses(reference);
  GeometryComparison out;
  out.poses = ComparePoses(model.cam_from_world, truth.cam_from_world);
  const Similarity3& s = out.poses.reference_from_model;
  out.reference_radius = truth.scene_radius > 0 ? truth.scene_radius : model.scene_radius * s.scale;
  if (!fs::exists(reference / kBundleFileName) || !fs::exists(bundle / kBundleFileName)) return out;
  const Bundle ours = ReadBundle(bundle), theirs = ReadBundle(reference);
  // Both meshes in the reference's local frame (re-centred on its origin, in double).
  TriangleMesh proxy = ours.mesh;
  for (Eigen::Vector3d& v : proxy.vertices) v = s.Apply(v + ours.origin) - theirs.origin;
  out.proxy = MeasureChamfer(proxy, theirs.mesh);
  // The views, posed in the reference's local frame.
  std::vector<ReferenceView> seen;
  if (!views.empty()) {
    seen = ReferenceViews(reference, views, theirs, nullptr);
  } else {
    for (const BundleView& v : ours.heldout_views) {
      const Rigid3 cam_from_theirs = s.CamFromReference(CamFromWorld(v.cam_from_local, ours.origin));
      seen.push_back({{v.name, v.camera, CamFromLocal(cam_from_theirs, theirs.origin)},
                      {},
                      v.mask.empty() ? fs::path() : bundle / v.mask});
    }
  }
  if (seen.empty()) return out;
  const MeshRayCaster proxy_rays(proxy), truth_rays(theirs.mesh);
  DepthAgreementOptions depth;
  depth.tolerance = out.depth_tolerance_share * (out.reference_radius > 0 ? out.reference_radius : theirs.scene.radius);
  Progress progress("eval: proxy depth", seen.size());
  for (const ReferenceView& v : seen) {
    const Image mask = v.mask.empty() ? Image() : ReadImage(v.mask);
    if (!mask.empty() && (mask.width != v.camera.camera.width || mask.height != v.camera.camera.height)) {
      ThrowIn(v.mask, StrCat("is ", mask.width, "x", mask.height, " but its camera is ", v.camera.camera.width, "x",
                             v.camera.camera.height));
    }
    out.depth.push_back({v.camera.name, MeasureDepthAgreement(proxy_rays, truth_rays, v.camera.camera,
                                                              v.camera.cam_from_local, mask, depth)});
    progress.Advance();
  }
  return out;
}

double GeometryComparison::WorstDepthWrongShare() const {
  double worst = 0.0;
  for (const ViewDepth& v : depth) worst = std::max(worst, v.depth.WrongShare());
  return worst;
}

GeometryComparison RunGeometryComparison(const EvalOptions& options) {
  CheckEvalOutputs(options);
  const GeometryComparison comparison = CompareGeometry(options.bundle, options.poses, options.reference);
  if (!options.json.empty()) WriteFileAtomically(options.json, GeometryComparisonJson(comparison) + "\n");
  return comparison;
}

std::string GeometryComparisonJson(const GeometryComparison& c) {
  const double unit = c.reference_radius > 0 ? c.reference_radius : 1.0;
  nlohmann::ordered_json poses{{"cameras", c.poses.views.size()},
                               {"median_rotation_deg", c.poses.median_rotation_deg},
                               {"worst_rotation_deg", c.poses.worst_rotation_deg},
                               {"median_center_error_share", c.poses.median_center_error / unit},
                               {"worst_center_error_share", c.poses.worst_center_error / unit}};
  nlohmann::ordered_json json{{"reference_radius", c.reference_radius}, {"poses", poses}};
  if (c.proxy) {
    json["proxy_chamfer_share"] = c.proxy->Symmetric() / unit;
  }
  nlohmann::ordered_json views = nlohmann::ordered_json::array();
  for (const ViewDepth& v : c.depth) {
    views.push_back({{"name", v.name},
                     {"scored_pixels", v.depth.scored},
                     {"depth_wrong_share", v.depth.WrongShare()},
                     {"no_proxy_share", v.depth.scored ? static_cast<double>(v.depth.missing) / static_cast<double>(v.depth.scored) : 0.0}});
  }
  json["depth"] = {{"tolerance_share_of_radius", c.depth_tolerance_share},
                   {"worst_depth_wrong_share", c.WorstDepthWrongShare()},
                   {"views", views}};
  return json.dump(2);
}

std::string FormatGeometryComparison(const GeometryComparison& c) {
  std::string s = FormatPoseComparison(c.poses, c.reference_radius);
  if (c.proxy) {
    const double unit = c.reference_radius > 0 ? c.reference_radius : 1.0;
    const auto percent = [&](double v) { return Fixed(100.0 * v / unit, 3) + "%"; };
    s += StrCat("  proxy:    chamfer ", percent(c.proxy->Symmetric()), " of the scene radius (proxy to reference ",
                percent(c.proxy->a_to_b), ", 90% within ", percent(c.proxy->a_to_b_p90), "; reference to proxy ",
                percent(c.proxy->b_to_a), ", 90% within ", percent(c.proxy->b_to_a_p90), ")\n");
  }
  if (!c.depth.empty()) {
    s += StrCat("  depth:    wrong (off the reference by more than ", Fixed(100.0 * c.depth_tolerance_share, 1),
                "% of the radius, or no proxy) on at most ", Fixed(100.0 * c.WorstDepthWrongShare(), 2),
                "% of a view's mask (edges aside)\n");
    for (const ViewDepth& v : c.depth) {
      s += StrCat("    ", v.name, "  depth wrong ", Fixed(100.0 * v.depth.WrongShare(), 2), "% of ", v.depth.scored,
                  " pixels", v.depth.missing ? StrCat(" (", v.depth.missing, " without proxy)") : "", "\n");
    }
  }
  return s;
}

}  // namespace ulr
