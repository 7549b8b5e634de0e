// An OpenGL 4.5 core context with no display, through EGL.
//
// Platforms, in the order "auto" tries them:
//  1. EGL device platform on a hardware device (NVIDIA's driver; Mesa on a DRM GPU),
//  2. Mesa's surfaceless platform (llvmpipe when there is no GPU),
//  3. any remaining EGL device (Mesa's software device).
// Nothing here touches X11 or Wayland: it works with DISPLAY unset.
#pragma once

#include <memory>
#include <string>

namespace ulr {

struct HeadlessContextOptions {
  // "auto", "device" (EGL device platform only) or "surfaceless" (Mesa only).
  // The ULR_EGL_PLATFORM environment variable overrides "auto".
  std::string platform = "auto";
  // With "device": which EGL device to use; -1 picks the first hardware device.
  int device_index = -1;
};

class HeadlessContext {
 public:
  // Creates the context and makes it current on this thread. Throws ulr::Error that
  // lists what each platform answered when no GL 4.5 core context can be made.
  explicit HeadlessContext(const HeadlessContextOptions& options = {});
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  void MakeCurrent() const;
  // e.g. "EGL surfaceless; OpenGL 4.5 (Core Profile) Mesa 22.3.6; llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string Description() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace ulr
