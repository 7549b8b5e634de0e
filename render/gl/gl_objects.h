// Owning, move-only wrappers for OpenGL objects (GL 4.5 core, direct state access).
//
// Each wrapper deletes its object in a noexcept destructor; a failure there is not
// fatal (Filament's rule: a failed glDelete* must not take the program down). They
// must be destroyed while their context is current: owners declare the context first.
#pragma once

#include <epoxy/gl.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ulr::gl {

template <typename Traits>
class Owned {
 public:
  Owned() = default;
  explicit Owned(GLuint id) : id_(id) {}
  ~Owned() { reset(); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() noexcept {
    if (id_ != 0) Traits::Destroy(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

struct TextureTraits {
  static void Destroy(GLuint id) noexcept { glDeleteTextures(1, &id); }
};
struct BufferTraits {
  static void Destroy(GLuint id) noexcept { glDeleteBuffers(1, &id); }
};
struct VertexArrayTraits {
  static void Destroy(GLuint id) noexcept { glDeleteVertexArrays(1, &id); }
};
struct FramebufferTraits {
  static void Destroy(GLuint id) noexcept { glDeleteFramebuffers(1, &id); }
};
struct RenderbufferTraits {
  static void Destroy(GLuint id) noexcept { glDeleteRenderbuffers(1, &id); }
};
struct ShaderTraits {
  static void Destroy(GLuint id) noexcept { glDeleteShader(id); }
};
struct ProgramTraits {
  static void Destroy(GLuint id) noexcept { glDeleteProgram(id); }
};
struct QueryTraits {
  static void Destroy(GLuint id) noexcept { glDeleteQueries(1, &id); }
};

using Texture = Owned<TextureTraits>;
using Buffer = Owned<BufferTraits>;
using VertexArray = Owned<VertexArrayTraits>;
using Framebuffer = Owned<FramebufferTraits>;
using Renderbuffer = Owned<RenderbufferTraits>;
using Shader = Owned<ShaderTraits>;
using Program = Owned<ProgramTraits>;
using Query = Owned<QueryTraits>;

Texture CreateTexture(GLenum target);
// Levels of a full mip chain for a width x height texture, down to 1x1.
int FullMipLevels(int width, int height);
Buffer CreateBuffer();
VertexArray CreateVertexArray();
Framebuffer CreateFramebuffer();
Renderbuffer CreateRenderbuffer();
Query CreateQuery(GLenum target);  // GL_TIME_ELAPSED, GL_SAMPLES_PASSED, ...

struct ShaderStage {
  GLenum type;              // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, ...
  std::string_view name;    // file name, for error messages
  std::string_view source;  // GLSL without the #version line (added here)
};

// Compiles and links; throws ulr::Error with the stage's file name, the GLSL version
// and the driver's info log on failure.
Program LinkProgram(const std::vector<ShaderStage>& stages);

// Throws ulr::Error naming `what` if glGetError reports anything.
void CheckErrors(std::string_view what);

}  // namespace ulr::gl
