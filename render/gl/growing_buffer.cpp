#include "render/gl/growing_buffer.h"

#include <algorithm>

namespace ulr::gl {

void GrowingBuffer::Upload(const void* data, size_t bytes) {
  // GL forbids empty storage and an empty SSBO binding; one word stands for nothing.
  const size_t needed = std::max<size_t>(bytes, 16);
  if (!buffer_ || needed > capacity_) {
    capacity_ = std::max(needed, 2 * capacity_);
    buffer_ = CreateBuffer();
    glNamedBufferStorage(buffer_.id(), static_cast<GLsizeiptr>(capacity_), nullptr, GL_DYNAMIC_STORAGE_BIT);
  }
  if (bytes > 0) glNamedBufferSubData(buffer_.id(), 0, static_cast<GLsizeiptr>(bytes), data);
}

void GrowingBuffer::BindStorage(GLuint binding) const {
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, buffer_.id());
}

}  // namespace ulr::gl
