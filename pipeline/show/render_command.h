// `ulr render`: the lumigraph, headless, from chosen cameras into image files.
#pragma once

#include <filesystem>
#include <string>

#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {

struct RenderOptions {
  std::filesystem::path bundle;   // bundle directory
  std::filesystem::path output;   // directory of frames to create
  std::string cameras = "orbit";  // views, heldout, orbit, a camera path (.json), or a COLMAP model directory
  int frames = 36;                // orbit: frames per turn
  int width = 480;                // orbit: frame size
  int height = 360;
  double elevation_deg = 15.0;    // orbit elevation
  std::string format = "png";     // png (sRGB, 8 bit) or exr (linear, float)
  BlendSettings blend;
  LumigraphLoadOptions load;
  bool force = false;             // replace an earlier `ulr render` output
  void Check() const;
};

struct RenderSummary {
  std::filesystem::path output;
  int frames = 0;
  double ms_per_frame = 0.0;
  double alpha = 0.0;
  int texture_size = 0;
  double gpu_mib = 0.0;
  std::string gl_description;
};

RenderSummary RunRender(const RenderOptions& options);
// What the command prints on stdout: where it wrote and what it did.
std::string FormatRenderSummary(const RenderSummary& s);

}  // namespace ulr
