#include "render/gl/gl_objects.h"

#include <algorithm>

#include "io/core/error.h"

namespace ulr::gl {
namespace {

constexpr std::string_view kGlslVersion = "#version 450 core\n";

std::string ShaderLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return log;
}

std::string ProgramLog(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
  glGetProgramInfoLog(program, length, nullptr, log.data());
  return log;
}

Shader CompileShader(const ShaderStage& stage) {
  Shader shader(glCreateShader(stage.type));
  // "#line 1" keeps driver line numbers equal to the file's own.
  const std::string header = std::string(kGlslVersion) + "#line 1\n";
  const char* sources[] = {header.c_str(), stage.source.data()};
  const GLint lengths[] = {static_cast<GLint>(header.size()),
                           static_cast<GLint>(stage.source.size())};
  glShaderSource(shader.id(), 2, sources, lengths);
  glCompileShader(shader.id());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    throw Error(StrCat("cannot compile shader ", stage.name, " (GLSL 450 core): ",
                       ShaderLog(shader.id())));
  }
  return shader;
}

}  // namespace

Texture CreateTexture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return Texture(id);
}
int FullMipLevels(int width, int height) {
  int levels = 1;
  for (int s = std::max(width, height); s > 1; s /= 2) ++levels;
  return levels;
}
namespace {
// One object from a glCreate* entry point (a pointer epoxy resolves at run time).
template <typename Object>
Object CreateOne(void (*create)(GLsizei, GLuint*)) {
  GLuint id = 0;
  create(1, &id);
  return Object(id);
}
}  // namespace
Buffer CreateBuffer() { return CreateOne<Buffer>(glCreateBuffers); }
VertexArray CreateVertexArray() { return CreateOne<VertexArray>(glCreateVertexArrays); }
Framebuffer CreateFramebuffer() { return CreateOne<Framebuffer>(glCreateFramebuffers); }
Renderbuffer CreateRenderbuffer() { return CreateOne<Renderbuffer>(glCreateRenderbuffers); }

Query CreateQuery(GLenum target) {
  GLuint id = 0;
  glCreateQueries(target, 1, &id);
  return Query(id);
}

Program LinkProgram(const std::vector<ShaderStage>& stages) {
  std::vector<Shader> shaders;
  Program program(glCreateProgram());
  std::string names;
  for (const ShaderStage& stage : stages) {
    shaders.push_back(CompileShader(stage));
    glAttachShader(program.id(), shaders.back().id());
    names += StrCat(names.empty() ? "" : " + ", stage.name);
  }
  glLinkProgram(program.id());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  for (const Shader& shader : shaders) glDetachShader(program.id(), shader.id());
  if (ok != GL_TRUE) {
    throw Error(StrCat("cannot link shader program ", names, ": ", ProgramLog(program.id())));
  }
  return program;
}

void CheckErrors(std::string_view what) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw Error(StrCat("OpenGL error 0x", std::hex, error, " in ", what));
}

}  // namespace ulr::gl
