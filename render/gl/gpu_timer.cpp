#include "render/gl/gpu_timer.h"

#include "io/core/error.h"

namespace ulr::gl {

GpuTimer::GpuTimer() : query_(CreateQuery(GL_TIME_ELAPSED)) {
  if (!query_) throw Error("GL: no timer query (GL_TIME_ELAPSED)");
}

void GpuTimer::Begin() { glBeginQuery(GL_TIME_ELAPSED, query_.id()); }

void GpuTimer::End() {
  glEndQuery(GL_TIME_ELAPSED);
  ended_ = true;
}

double GpuTimer::Milliseconds() const {
  if (!ended_) return 0.0;
  GLuint64 nanoseconds = 0;
  glGetQueryObjectui64v(query_.id(), GL_QUERY_RESULT, &nanoseconds);  // waits for the result
  return static_cast<double>(nanoseconds) * 1e-6;
}

}  // namespace ulr::gl
