#include "render/lumigraph/surface_maps.h"

#include "io/core/error.h"
#include "render/gl/geometry_buffer.h"
#include "render/gl/gl_objects.h"
#include "render/gl/gpu_mesh.h"
#include "render/gl/projection.h"
#include "render/gl/shader_library.h"

namespace ulr {

struct SurfaceMapRenderer::Gpu {
  explicit Gpu(const TriangleMesh& recentred) : mesh(recentred) {}
  GpuMesh mesh;
  gl::Program program;
  GLint clip = -1;
  std::unique_ptr<GeometryBuffer> target;  // the last camera's size
};

SurfaceMapRenderer::SurfaceMapRenderer(const TriangleMesh& mesh, const SceneFrame& scene)
    : origin_(scene.center), radius_(scene.radius) {
  if (mesh.faces.empty()) throw Error("surface maps: the proxy has no faces");
  gpu_ = std::make_unique<Gpu>(RecentredMesh(mesh, origin_));
  gpu_->program =
      gl::LinkProgram({{GL_VERTEX_SHADER, "lumigraph.vert", ShaderSource("lumigraph.vert")},
                       {GL_FRAGMENT_SHADER, "lumigraph_prepass.frag", ShaderSource("lumigraph_prepass.frag")}});
  gpu_->clip = glGetUniformLocation(gpu_->program.id(), "u_clip_from_local");
  gl::CheckErrors("loading the surface map renderer");
}

SurfaceMapRenderer::~SurfaceMapRenderer() = default;

SurfaceMap SurfaceMapRenderer::Render(const PinholeCamera& camera, const Rigid3& cam_from_local) {
  if (!gpu_->target || gpu_->target->width() != camera.width || gpu_->target->height() != camera.height) {
    gpu_->target = std::make_unique<GeometryBuffer>(camera.width, camera.height);
  }
  const Eigen::Matrix4f clip =
      ToFloat(ClipAroundSphere(camera, CamFromLocal(cam_from_local, origin_), radius_, 4.0));
  gpu_->target->DrawNearestSurface(gpu_->program.id(), gpu_->clip, clip, gpu_->mesh);

  SurfaceMap map;
  map.width = camera.width;
  map.height = camera.height;
  const size_t pixels = static_cast<size_t>(camera.width) * camera.height;
  map.position.resize(pixels);
  map.normal.resize(pixels);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  const auto bytes = static_cast<GLsizei>(pixels * sizeof(Eigen::Vector4f));
  glGetTextureImage(gpu_->target->positions(), 0, GL_RGBA, GL_FLOAT, bytes, map.position.data());
  glGetTextureImage(gpu_->target->normals(), 0, GL_RGBA, GL_FLOAT, bytes, map.normal.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::CheckErrors("reading back a surface map");
  return map;
}

}  // namespace ulr
