// `ulr preview`: a turntable of frames from a bundle, textured from the nearest view.
#pragma once

#include <filesystem>
#include <string>

namespace ulr {

struct PreviewOptions {
  std::filesystem::path bundle;  // bundle directory to read
  std::filesystem::path output;  // directory of frames to create
  int frames = 24;               // frames in one turn
  int width = 320;               // frame size, pixels
  int height = 240;
  double elevation_deg = 15.0;   // orbit elevation above the scene's horizon
  bool force = false;            // replace an existing preview directory
  void Check() const;
};

struct PreviewSummary {
  std::filesystem::path output;
  int frames = 0;
  double ms_per_frame = 0.0;
  std::string gl_description;
};

PreviewSummary RunPreview(const PreviewOptions& options);
// What the command prints on stdout: where it wrote and what it did.
std::string FormatPreviewSummary(const PreviewSummary& s);

}  // namespace ulr
