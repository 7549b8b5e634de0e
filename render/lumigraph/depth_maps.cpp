#include "render/lumigraph/depth_maps.h"

#include <limits>

#include "io/core/error.h"
#include "render/gl/projection.h"
#include "render/gl/shader_library.h"
#include "render/lumigraph/view_layers.h"

namespace ulr {

Eigen::Matrix4d DepthMapClip(const BundleView& view, const Eigen::Vector3d& origin, double radius,
                             Eigen::Vector2i content, int lw, int lh) {
  // The view's camera at layer resolution, drawn into the layer's top-left content.
  PinholeCamera layer_camera = view.camera;
  const double sx = static_cast<double>(content.x()) / layer_camera.width;
  const double sy = static_cast<double>(content.y()) / layer_camera.height;
  layer_camera.fx *= sx;
  layer_camera.cx *= sx;
  layer_camera.fy *= sy;
  layer_camera.cy *= sy;
  layer_camera.width = lw;
  layer_camera.height = lh;
  return ClipAroundSphere(layer_camera, CamFromLocal(view.cam_from_local, origin), radius, kDepthMapMargin);
}

DepthMaps::DepthMaps(const std::vector<BundleView>& views, const GpuMesh& mesh, const Eigen::Vector3d& origin,
                     double radius, int texture_size, int lw, int lh)
    : texture_(gl::CreateTexture(GL_TEXTURE_2D_ARRAY)) {
  const GLsizei count = static_cast<GLsizei>(views.size());
  const GLuint depths = texture_.id();
  glTextureStorage3D(depths, 1, GL_R32F, lw, lh, count);
  glTextureParameteri(depths, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(depths, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(depths, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(depths, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl::Renderbuffer z_buffer = gl::CreateRenderbuffer();
  glNamedRenderbufferStorage(z_buffer.id(), GL_DEPTH_COMPONENT32F, lw, lh);
  gl::Framebuffer framebuffer = gl::CreateFramebuffer();
  glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, z_buffer.id());
  const gl::Program depth_program =
      gl::LinkProgram({{GL_VERTEX_SHADER, "lumigraph_depth.vert", ShaderSource("lumigraph_depth.vert")},
                       {GL_FRAGMENT_SHADER, "lumigraph_depth.frag", ShaderSource("lumigraph_depth.frag")}});
  const GLuint program = depth_program.id();
  glUseProgram(program);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  for (size_t i = 0; i < views.size(); ++i) {
    glNamedFramebufferTextureLayer(framebuffer.id(), GL_COLOR_ATTACHMENT0, depths, 0, static_cast<GLint>(i));
    if (glCheckNamedFramebufferStatus(framebuffer.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("lumigraph: depth-map framebuffer incomplete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.id());
    const Eigen::Vector2i content = LayerContentSize(views[i].camera, texture_size);
    glViewport(0, 0, lw, lh);
    const float nothing[4] = {std::numeric_limits<float>::max(), 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, nothing);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    const Eigen::Matrix4f clip = ToFloat(DepthMapClip(views[i], origin, radius, content, lw, lh));
    const Rigid3 cam_from_gpu = CamFromLocal(views[i].cam_from_local, origin);
    const Eigen::Matrix4f cam = ToFloat(cam_from_gpu.Matrix());
    glUniformMatrix4fv(glGetUniformLocation(program, "u_clip_from_local"), 1, GL_FALSE, clip.data());
    glUniformMatrix4fv(glGetUniformLocation(program, "u_cam_from_local"), 1, GL_FALSE, cam.data());
    mesh.Draw();
  }
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::CheckErrors("rendering the depth maps");
}

}  // namespace ulr
