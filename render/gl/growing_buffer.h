// A shader storage buffer refilled every frame: its storage grows (doubling) only when
// the data outgrows it, so a steady frame allocates nothing.
#pragma once

#include <cstddef>

#include "render/gl/gl_objects.h"

namespace ulr::gl {

class GrowingBuffer {
 public:
  // Replaces the contents with `bytes` bytes of `data` (needs a current context).
  void Upload(const void* data, size_t bytes);
  // Binds to an indexed GL_SHADER_STORAGE_BUFFER binding point.
  void BindStorage(GLuint binding) const;

 private:
  Buffer buffer_;
  size_t capacity_ = 0;
};

}  // namespace ulr::gl
