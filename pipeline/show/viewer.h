// `ulr view`: the lumigraph in a window (GLFW), interactive.
//
// Mouse: left drag orbits, right (or shift-left) drag pans, wheel zooms.
// Keys: M mode (improved/buehler/diffuse), O occlusion, + / - alpha, 0 automatic alpha,
//       B view selection's dropped-weight budget (0, 0.001, 0.01, 0.05),
//       N snap to the nearest source view, F source-camera frusta, S screenshot,
//       R start/stop recording a camera path, Q or Esc quit.
// The status line (mode, occlusion, alpha, the selection's error bound, the share of the
// window drawn, FPS, recording) is on screen and in the window title. While the camera
// moves, frames are drawn smaller (and stretched) to hold `target_fps`; when it rests,
// one frame at full size, and nothing more is drawn until something changes.
#pragma once

#include <filesystem>

#include "pipeline/show/frame_rate_governor.h"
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
  double target_fps = 10.0;          // while the camera moves; 0: always full size
  // Orbit this many frames as if dragged (3 degrees a frame), print the frame rate and
  // the size drawn while moving on stdout, and quit: the interactive speed, measured.
  int orbit_frames = 0;
  BlendSettings blend;
  LumigraphLoadOptions load;
  void Check() const;  // throws ulr::Error naming the bad option
};

// Returns when the window closes. Throws ulr::Error without a display.
void RunViewer(const ViewerOptions& options);

}  // namespace ulr
