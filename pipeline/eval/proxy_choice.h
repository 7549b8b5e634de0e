// Which of several proxy meshes the photos themselves prefer: each candidate renders
// some of the bundle's own blend views from the others (those views left out of the
// blend, as held-out views are), scored inside their masks. The bundle's held-out views
// are never looked at, so `ulr eval` on them stays an honest score of the choice.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/bundle/bundle.h"
#include "io/geometry/mesh.h"
#include "pipeline/eval/scoring.h"

namespace ulr {

struct ProxyChoiceOptions {
  int every = 6;            // every n-th blend view is left out and rendered (at least 2)
  int max_views = 12;       // at most this many such views, spread over the capture
  int texture_size = 512;   // the other views' longest side on the GPU
  int render_size = 400;    // the rendered views' longest side (scaled down, never up)
  // A later candidate replaces an earlier one only if it scores this much better: the
  // first is the one to keep when the photos cannot tell them apart.
  double margin_db = 0.2;

  void Check() const;  // throws ulr::Error naming the bad field
};

struct ProxyCandidate {
  std::string name;           // e.g. "poisson"
  const TriangleMesh* mesh;   // in the bundle's local frame
};

struct ProxyChoice {
  struct Score {
    std::string name;
    double mean_psnr_db = 0.0;   // over the left-out views, inside their masks
    double min_coverage = 1.0;   // the least share of a left-out mask the proxy covers
  };
  std::vector<Score> scores;     // one per candidate, in the candidates' order
  size_t chosen = 0;
  int views = 0;                 // left-out views each candidate rendered
  double seconds = 0.0;
  // e.g. "visibility, by 12 of its own photos left out: 18.91 dB (covered 100%) against
  // poisson 17.96 dB (99.8%)"
  std::string Describe() const;
};

// The blend views left out: every n-th, at most max_views of them, spread evenly; none
// when the bundle has fewer than 2 x every views (too few to leave any out).
std::vector<size_t> LeftOutViews(size_t blend_views, const ProxyChoiceOptions& options);

// The bundle with the views `left_out` (ascending blend-view indices) out of its blend
// set, and no held-out views: what renders the left-out views from the others.
Bundle WithoutLeftOutViews(const Bundle& bundle, const std::vector<size_t>& left_out);

// A blend view read as a reference, scaled to `render_size` on its longer side (never up).
LoadedReference ReadLeftOut(const BundleView& view, const std::filesystem::path& directory, int render_size);

// Renders through a headless GL context of its own. Throws ulr::Error when no view can be
// left out, a view's image or mask is unreadable, or no GL context can be made.
ProxyChoice ChooseProxyBySourcePhotos(const Bundle& bundle, const std::filesystem::path& directory,
                                      const std::vector<ProxyCandidate>& candidates,
                                      const ProxyChoiceOptions& options = {});

// A proxy made beside the one a bundle was written with, in the frame the bundle was
// made in (before its re-centring).
struct ProxyAlternative {
  std::string name;   // e.g. "visibility"
  TriangleMesh mesh;
  std::string route;  // how it was made, as the summary says it
};

// The bundle in `directory`, written with the proxy `written` names (made the way `route`
// says), keeps `alternative` instead where its own photos render that better by the
// margin: the mesh, the scene's sphere, `route` and the provenance's "proxy" then follow.
// The provenance's "surface_choice" records the choice either way. Where the photos
// cannot choose (no GL context, too few views) the written proxy stays and the reason is
// said. Returns the choice as a summary line.
std::string KeepTheProxyThePhotosPrefer(const std::filesystem::path& directory, const std::string& written,
                                        ProxyAlternative alternative, std::string& route,
                                        const ProxyChoiceOptions& options = {});

}  // namespace ulr
