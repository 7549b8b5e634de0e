// `ulr import-psz PROJECT OUT`: a lumigraph bundle from an Agisoft PhotoScan / Metashape
// project. Photos are undistorted with Agisoft's exact frame model (no fit to OpenCV's
// coefficients), poses stay in the chunk's own frame (re-centred in double), the chunk's
// transform to world (often ECEF, ~4e6 m) is recorded in the bundle's provenance.
//
// Inputs: a PhotoScan .psz (a zip with a flat doc.xml), a Metashape .psx with its
// NAME.files/ tree of nested zips (project.zip -> N/chunk.zip -> N/0/frame.zip), a
// .psz holding such a tree, or a cameras.xml export (with --photos and --mesh).
//
// The proxy, in this order: --mesh; the project's own model (model.zip, the active one;
// simplified to max_faces); its tie points (flat tables or point_cloud.zip, seen by 3+
// cameras within 2 px); else points triangulated from the undistorted photos with the
// imported cameras held fixed (known_pose_points.h). Points go through reconstruct's
// route (proxy/sparse_proxy.h): with the project's masks (or masks estimated from the
// photos: estimate_masks), the points inside them, the visual hull, the floor; Poisson.
// The project's masks (masks.zip) go into the bundle through the same undistortion.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/agisoft/agisoft_archive.h"
#include "pipeline/appearance/appearance.h"
#include "pipeline/proxy/proxy_surface.h"

namespace ulr {

// When import-psz estimates object masks (ImportPszOptions::estimate_masks).
enum class MaskEstimation { kAuto, kAlways, kNever };
const char* MaskEstimationName(MaskEstimation when);        // "auto", "always", "never"
MaskEstimation ParseMaskEstimation(const std::string& name);  // throws ulr::Error naming the choices

struct ImportPszOptions {
  std::filesystem::path project;    // .psz, .psx or cameras.xml
  std::filesystem::path output;     // bundle directory to create
  int chunk = -1;                   // chunk id; -1: the active chunk (else the first)
  std::filesystem::path photos;     // where to look for photos by file name (besides the project's folder)
  std::filesystem::path mesh;       // proxy mesh (PLY, chunk coordinates); default: the project's model, else its tie points
  // The project's model is simplified to at most this many faces (0: kept whole). The
  // renderer draws the proxy once per view for the depth maps that decide occlusion and
  // once per frame, and only its depth matters: a photogrammetry model of millions of
  // faces costs that many times over and changes no pixel's choice of photos. The error
  // the simplification made is reported (docs/user-guide.md, "import-psz").
  size_t max_faces = 300000;
  // Intermediate files (the Poisson mesher's input and output, the project's masks as
  // files); default: OUTPUT.workspace beside the output, removed when the import succeeds.
  // A folder given here is kept.
  std::filesystem::path workspace;
  bool allow_missing_photos = false;  // import the cameras whose photos exist (else an error listing them)
  int holdout_every = 0;            // every Nth camera held out for `ulr eval` (0: none)
  int max_size = 0;                 // longest side of undistorted images (0: keep)
  int threads = 0;                  // poisson_mesher threads; 0: all cores
  bool force = false;               // replace an existing bundle
  // For a project without masks whose proxy is made from points: the object's masks
  // estimated from the undistorted photos as reconstruct estimates them (GrabCut seeded
  // by the points where the cameras look, proxy/mask_estimate.h), for the visual hull
  // and the bundle's views. "auto": for the triangulated points only, reconstruct's own
  // route for points it made, not for the project's tie points, which make a proxy alone
  // and need not be of one object on a background (a test field filling its photos);
  // both measured in docs/benchmarks.md. Or always, or never.
  MaskEstimation estimate_masks = MaskEstimation::kAuto;
  // A proxy from points: auto, poisson, visibility or visibility-poisson, as for
  // reconstruct (proxy/sparse_proxy.h, eval/proxy_choice.h)
  ProxySurface surface = ProxySurface::kAuto;
  AppearanceOptions appearance;     // the photos' gains, fitted once the bundle is made
  void Check() const;
};

struct ImportPszSummary {
  std::filesystem::path output;
  std::string layout;
  int cameras = 0;                 // in the chunk
  int imported = 0;
  int heldout = 0;
  int not_aligned = 0;             // no transform: skipped
  int disabled = 0;                // skipped
  std::vector<std::string> missing_photos;  // skipped with --allow-missing-photos
  std::string proxy_route;                  // what the proxy was made from
  std::string surface_choice;               // --surface auto from points: which surface and why; else empty
  std::vector<std::string> proxy_passed_over;  // the project's other sources, and why not used
  std::string masks;                        // "masks.zip: 66 of 66 cameras", or empty
  std::vector<std::string> notes;           // what the project names but lacks, which model was chosen
  std::string appearance;                   // what the appearance stage chose and why
  double seconds = 0.0;
};

ImportPszSummary RunImportPsz(const ImportPszOptions& options);
// What the command prints on stdout: where it wrote and what it did.
std::string FormatImportPszSummary(const ImportPszSummary& s);

}  // namespace ulr
