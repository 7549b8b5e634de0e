#include "pipeline/cli/blend_options.h"

#include "pipeline/cli/named_option.h"

namespace ulr::cli {

void AddBlendOptions(CLI::App* cmd, BlendSettings& blend, LumigraphLoadOptions& load) {
  AddNamedOption(cmd, "--mode", blend.mode, ParseBlendMode, BlendModeName(blend.mode),
                 "Blending: improved (Berrier et al., all views), buehler (k nearest, Buehler et "
                 "al. 2001), diffuse (view-independent, like an exported texture)");
  cmd->add_option("--alpha", blend.alpha,
                  "Exponent of the improved weight, 1..10000; 0 = from the capture's angular density")
      ->capture_default_str();
  cmd->add_option("--k", blend.k, "Views per pixel for --mode buehler (1..16)")->capture_default_str();
  cmd->add_flag("!--no-occlusion", blend.occlusion, "Skip the per-view depth test");
  cmd->add_option("--depth-tolerance", blend.depth_epsilon,
                  "Relative depth tolerance of the occlusion test (slope adds to it)")
      ->capture_default_str();
  cmd->add_option("--border-fade", blend.border_fade,
                  "Fade width at each view's image border, fraction of its short side")
      ->capture_default_str();
  AddNamedOption(cmd, "--fallback", blend.fallback, ParseFallback, FallbackName(blend.fallback),
                 "Where no view has weight: nearest (unoccluded view), mesh (grey proxy), transparent");
  cmd->add_option("--max-dropped-weight", blend.max_dropped_weight,
                  "View selection's budget: the largest share of a pixel's weight the views dropped "
                  "from its tile may carry (a colour moves by at most this); 0 = exact")
      ->capture_default_str();
  cmd->add_option("--selection-tile", blend.selection_tile,
                  "Output pixels per side of a view-selection tile; 0 = no selection (every pixel "
                  "blends every view)")
      ->capture_default_str();
  cmd->add_option("--texture-size", load.texture_size, "Longest side of each view on the GPU, pixels")
      ->capture_default_str();
  cmd->add_option("--view-stride", load.view_stride, "Use every Nth of the bundle's views (1 = all)")
      ->capture_default_str();
  cmd->add_option("--gpu-memory", load.gpu_memory_mib,
                  "GPU memory budget for views and depth maps, MiB (texture size shrinks to fit)")
      ->capture_default_str();
}

}  // namespace ulr::cli
