#include "render/preview/nearest_view_renderer.h"

#include <epoxy/gl.h>

#include <vector>

#include "io/core/error.h"
#include "render/gl/gl_objects.h"
#include "render/gl/gpu_mesh.h"
#include "render/gl/offscreen_target.h"
#include "render/gl/projection.h"
#include "render/gl/shader_library.h"

namespace ulr {
namespace {

gl::Texture UploadSrgbTexture(const Image& image) {
  std::vector<uint8_t> rgba(static_cast<size_t>(image.width) * image.height * 4, 255);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        const int source = std::min(c, image.channels - 1);  // grey images repeat
        rgba[(static_cast<size_t>(y) * image.width + x) * 4 + c] =
            QuantizeUnorm8(image.at(x, y, source));
      }
    }
  }
  gl::Texture texture = gl::CreateTexture(GL_TEXTURE_2D);
  glTextureStorage2D(texture.id(), gl::FullMipLevels(image.width, image.height), GL_SRGB8_ALPHA8, image.width, image.height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture.id(), 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                      rgba.data());
  glGenerateTextureMipmap(texture.id());
  glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

}  // namespace

struct NearestViewRenderer::Gpu {
  gl::Program program;
  GpuMesh mesh;
  gl::Texture photo;
  int photo_view = -1;
  std::unique_ptr<OffscreenTarget> target;
};

NearestViewRenderer::NearestViewRenderer(const Bundle& bundle, std::filesystem::path directory)
    : bundle_(bundle), directory_(std::move(directory)) {
  gpu_ = std::unique_ptr<Gpu>(new Gpu{
      gl::LinkProgram(
          {{GL_VERTEX_SHADER, "preview_nearest.vert", ShaderSource("preview_nearest.vert")},
           {GL_FRAGMENT_SHADER, "preview_nearest.frag", ShaderSource("preview_nearest.frag")}}),
      GpuMesh(bundle.mesh), gl::Texture(), -1, nullptr});
}

NearestViewRenderer::~NearestViewRenderer() = default;


int NearestViewRenderer::NearestView(const Rigid3& cam_from_local) const {
  const Eigen::Vector3d direction = (CameraCenter(cam_from_local) - bundle_.scene.center).normalized();
  int best = 0;
  double best_cos = -2.0;
  for (size_t i = 0; i < bundle_.views.size(); ++i) {
    const Eigen::Vector3d d =
        (CameraCenter(bundle_.views[i].cam_from_local) - bundle_.scene.center).normalized();
    if (d.dot(direction) > best_cos) {
      best_cos = d.dot(direction);
      best = static_cast<int>(i);
    }
  }
  return best;
}

Image NearestViewRenderer::Render(const PinholeCamera& camera, const Rigid3& cam_from_local) {
  const int view_index = NearestView(cam_from_local);
  const BundleView& view = bundle_.views[view_index];
  if (gpu_->photo_view != view_index) {
    gpu_->photo = UploadSrgbTexture(ReadImage(directory_ / view.image));
    gpu_->photo_view = view_index;
  }
  if (!gpu_->target || gpu_->target->width() != camera.width ||
      gpu_->target->height() != camera.height) {
    gpu_->target = std::make_unique<OffscreenTarget>(camera.width, camera.height);
  }
  gpu_->target->Bind();
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);

  const double radius = bundle_.scene.radius;
  const double distance = (CameraCenter(cam_from_local) - bundle_.scene.center).norm();
  const double near = std::max(1e-3 * radius, distance - 2.0 * radius);
  const double far = distance + 2.0 * radius;
  const GLuint program = gpu_->program.id();
  glUseProgram(program);
  const Eigen::Matrix4f clip = ToFloat(ClipFromCamera(camera, near, far) * cam_from_local.Matrix());
  glUniformMatrix4fv(glGetUniformLocation(program, "u_clip_from_local"), 1, GL_FALSE, clip.data());
  const Eigen::Matrix4f view_from_local = ToFloat(view.cam_from_local.Matrix());
  glUniformMatrix4fv(glGetUniformLocation(program, "u_view_from_local"), 1, GL_FALSE,
                     view_from_local.data());
  glUniform4f(glGetUniformLocation(program, "u_view_intrinsics"), static_cast<float>(view.camera.fx),
              static_cast<float>(view.camera.fy), static_cast<float>(view.camera.cx),
              static_cast<float>(view.camera.cy));
  glUniform2f(glGetUniformLocation(program, "u_view_size"), static_cast<float>(view.camera.width),
              static_cast<float>(view.camera.height));
  const Eigen::Vector3f eye = CameraCenter(cam_from_local).cast<float>();
  glUniform3fv(glGetUniformLocation(program, "u_eye"), 1, eye.data());
  glBindTextureUnit(0, gpu_->photo.id());
  glUniform1i(glGetUniformLocation(program, "u_photo"), 0);
  gpu_->mesh.Draw();
  glUseProgram(0);
  gl::CheckErrors("rendering a preview frame");
  return gpu_->target->ReadRgba();
}

}  // namespace ulr
