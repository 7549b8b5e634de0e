// The blend's vocabulary, shared by every command that renders a lumigraph and by the
// viewer: the weighting modes, the fallback, the per-frame settings and the load-time
// options, their names on the command line and their checks.
#pragma once

#include <memory>
#include <string>

#include "render/lumigraph/view_layers.h"

namespace ulr {

enum class BlendMode : int {
  kImproved = 0,  // Berrier et al.: w = 1/(1 - c^alpha) - 1 over all views
  kBuehler = 1,   // Buehler et al. 2001: k nearest by angle, w = 1/penalty - 1/thresh
  kDiffuse = 2,   // view-independent: weights by alignment with the surface normal
};

enum class Fallback : int {
  kNearestView = 0,  // where no view has weight: the nearest unoccluded view that sees p
  kMeshColor = 1,    // the bare, grey-shaded proxy
  kTransparent = 2,  // alpha 0
};

// Per-frame settings (what `ulr view` changes live).
struct BlendSettings {
  BlendMode mode = BlendMode::kImproved;
  double alpha = 0.0;             // exponent of the improved weight; 0 = automatic
  int k = 4;                      // Buehler's k nearest views (1..16)
  bool occlusion = true;          // per-view depth test
  double depth_epsilon = 0.005;   // relative depth tolerance of the occlusion test
  double border_fade = 0.04;      // fade width at image borders, fraction of the short side
  Fallback fallback = Fallback::kNearestView;
  // View selection: the largest share of a pixel's weight that the views
  // dropped from its tile's list may carry; a colour moves by at most this. 0: only views
  // that cannot weigh anything there are dropped, and the picture is the exact blend's,
  // bit for bit. Buehler's k nearest is always exact; diffuse never selects.
  double max_dropped_weight = 0.01;
  // Output pixels per side of a selection tile; 0: no selection, every pixel loops over
  // every view (the renderer without view selection).
  int selection_tile = 16;

  // Each field finite and in its documented range; throws ulr::Error naming the option
  // as the command line spells it.
  void Check() const;
};

// Load-time options: what goes to the GPU.
struct LumigraphLoadOptions {
  int texture_size = 1024;       // longest side of a view on the GPU (never upscaled)
  double gpu_memory_mib = 2048;  // budget for colour + depth: texture_size shrinks to fit
  // Load every Nth of the bundle's views (1: all): a sparser light field for less memory
  // and time; the automatic alpha follows the sparser capture.
  int view_stride = 1;
  // Applied to each view's layer before upload; empty: none. `ulr export-web` passes
  // the JPEG round trip of what it ships, to measure what a browser will show.
  LayerFilter layer_filter;
  // Layers made by earlier renderers over the same bundle, taken instead of reading and
  // resizing the photos again, and where this renderer leaves the ones it made; null:
  // none. Shared, so it outlives the renderers that use it.
  std::shared_ptr<ViewLayerCache> layer_cache;

  void Check() const;  // as BlendSettings::Check
};

// "improved" (or "ulr"), "buehler", "diffuse" <-> BlendMode; "nearest", "mesh",
// "transparent" <-> Fallback. The parsers throw ulr::Error naming the choices.
BlendMode ParseBlendMode(const std::string& name);
std::string BlendModeName(BlendMode mode);
Fallback ParseFallback(const std::string& name);
std::string FallbackName(Fallback fallback);

// The options of `ulr render` (and eval, bench, view) that give these settings, those
// that differ from the defaults only, each number as it reads back exactly:
// " --mode buehler --k 6 --texture-size 512". Empty for the defaults.
std::string BlendCommandLine(const BlendSettings& blend, const LumigraphLoadOptions& load);

}  // namespace ulr
