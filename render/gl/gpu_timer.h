// GPU time of a stretch of GL commands, from a GL_TIME_ELAPSED query (ARB_timer_query,
// core since 3.3): what the GPU spent on them, apart from the CPU's wait for a readback
// that a wall clock around Render() also counts.
#pragma once

#include "render/gl/gl_objects.h"

namespace ulr::gl {

class GpuTimer {
 public:
  GpuTimer();  // needs a current context
  // Commands between Begin() and End() are timed; one stretch at a time.
  void Begin();
  void End();
  // Waits for the GPU to finish the stretch; milliseconds. 0 before the first End().
  double Milliseconds() const;

 private:
  Query query_;
  bool ended_ = false;
};

}  // namespace ulr::gl
