// `ulr view`: the lumigraph in a window (GLFW), interactive.
//
// Mouse: left drag orbits, right (or shift-left) drag pans, wheel zooms.
// Keys: M mode (improved/buehler/diffuse), O occlusion, + / - alpha, 0 automatic alpha,
//       N snap to the nearest source view, F source-camera frusta, S screenshot,
//       R start/stop recording a camera path, Q or Esc quit.
// The status line (mode, occlusion, alpha, FPS, recording) is the window title.
#pragma once

#include <filesystem>

#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {

struct ViewerOptions {
  std::filesystem::path bundle;      // bundle directory
  int width = 960;                   // window size (a played path sets its own)
  int height = 720;
  std::filesystem::path play;        // camera path to replay (.json), optional
  std::filesystem::path record;      // where R saves the recorded camera path
  std::filesystem::path screenshot;  // where S (or --exit) saves the window's pixels (PNG)
  bool exit_after_play = false;      // with `play`: quit after the last frame, saving `screenshot`
  bool frusta = false;               // show source cameras at start
  BlendSettings blend;
  LumigraphLoadOptions load;
};

// Returns when the window closes. Throws ulr::Error without a display.
void RunViewer(const ViewerOptions& options);

}  // namespace ulr
