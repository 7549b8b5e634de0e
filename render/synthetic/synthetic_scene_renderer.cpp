#include "render/synthetic/synthetic_scene_renderer.h"

#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "io/core/error.h"
#include "render/gl/gl_objects.h"
#include "render/gl/gpu_mesh.h"
#include "render/gl/offscreen_target.h"
#include "render/gl/projection.h"
#include "render/gl/shader_library.h"

namespace ulr {
namespace {

TriangleMesh MakeBackdropSphere(double radius) {
  constexpr int kRings = 48, kSegments = 96;
  TriangleMesh mesh;
  for (int r = 0; r <= kRings; ++r) {
    const double theta = std::numbers::pi * r / kRings;
    for (int s = 0; s <= kSegments; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / kSegments;
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      mesh.vertices.push_back(radius * d);
      mesh.normals.push_back(-d);  // seen from inside
    }
  }
  const auto index = [](int r, int s) { return static_cast<uint32_t>(r * (kSegments + 1) + s); };
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      mesh.faces.push_back({index(r, s), index(r + 1, s), index(r + 1, s + 1)});
      mesh.faces.push_back({index(r, s), index(r + 1, s + 1), index(r, s + 1)});
    }
  }
  return mesh;
}

GLint Uniform(const gl::Program& program, const char* name) {
  return glGetUniformLocation(program.id(), name);
}

}  // namespace

struct SyntheticSceneRenderer::Gpu {
  gl::Program program;
  gl::Program depth_program;  // the same vertices, no colour: the depth pre-pass
  GpuMesh object;
  GpuMesh backdrop;
  std::optional<GpuMesh> support;
  // One target per size: a photo through a lens and its ideal pinhole twin alternate
  // between two sizes, and re-creating targets every shot grew the driver's heap.
  std::map<std::pair<int, int>, std::unique_ptr<OffscreenTarget>> targets;
};

SyntheticSceneRenderer::SyntheticSceneRenderer(const TriangleMesh& object, const SyntheticLook& look,
                                               double backdrop_radius, const TriangleMesh& support)
    : look_(look) {
  gpu_ = std::unique_ptr<Gpu>(new Gpu{
      gl::LinkProgram({{GL_VERTEX_SHADER, "synth_surface.vert", ShaderSource("synth_surface.vert")},
                       {GL_FRAGMENT_SHADER, "synth_surface.frag",
                        ShaderSource("synth_surface.frag")}}),
      gl::LinkProgram({{GL_VERTEX_SHADER, "synth_surface.vert", ShaderSource("synth_surface.vert")},
                       {GL_FRAGMENT_SHADER, "synth_depth.frag", ShaderSource("synth_depth.frag")}}),
      GpuMesh(object), GpuMesh(MakeBackdropSphere(backdrop_radius)), std::nullopt, {}});
  if (!support.faces.empty()) gpu_->support.emplace(support);
}

SyntheticSceneRenderer::~SyntheticSceneRenderer() = default;

Image SyntheticSceneRenderer::Render(const SyntheticShot& shot) {
  if (shot.lights.size() > 8) throw Error("synthetic scene: at most 8 lights");
  if (shot.fiducials.size() > 16) throw Error("synthetic scene: at most 16 fiducials");
  std::unique_ptr<OffscreenTarget>& slot = gpu_->targets[{shot.camera.width, shot.camera.height}];
  if (!slot) slot = std::make_unique<OffscreenTarget>(shot.camera.width, shot.camera.height);
  const OffscreenTarget& target = *slot;
  target.Bind();
  glClearColor(static_cast<float>(shot.background.x()), static_cast<float>(shot.background.y()),
               static_cast<float>(shot.background.z()), 0.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // two-sided: open concavities show their insides
  glDisable(GL_BLEND);

  const Eigen::Matrix4d clip_from_object =
      ClipFromCamera(shot.camera, shot.near, shot.far) * shot.cam_from_object.Matrix();
  const Eigen::Matrix4f m = ToFloat(clip_from_object);
  // Depth first, so that the costly procedural shading below runs once per pixel, not
  // once per surface layer drawn before the nearest (the jug's far wall, its inside).
  glUseProgram(gpu_->depth_program.id());
  glUniformMatrix4fv(Uniform(gpu_->depth_program, "u_clip_from_object"), 1, GL_FALSE, m.data());
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  gpu_->object.Draw();
  if (gpu_->support) gpu_->support->Draw();
  if (shot.cluttered_backdrop) gpu_->backdrop.Draw();
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);

  const gl::Program& program = gpu_->program;
  glUseProgram(program.id());
  glUniformMatrix4fv(Uniform(program, "u_clip_from_object"), 1, GL_FALSE, m.data());
  const Eigen::Vector3f eye = CameraCenter(shot.cam_from_object).cast<float>();
  glUniform3fv(Uniform(program, "u_eye"), 1, eye.data());
  glUniform1i(Uniform(program, "u_material"), static_cast<int>(look_.material));
  glUniform1ui(Uniform(program, "u_seed"), look_.seed);
  glUniform1f(Uniform(program, "u_texture_scale"), static_cast<float>(look_.texture_scale));
  glUniform1f(Uniform(program, "u_roughness"), static_cast<float>(look_.roughness));
  const Eigen::Vector3f f0 = look_.metal_f0.cast<float>();
  glUniform3fv(Uniform(program, "u_metal_f0"), 1, f0.data());
  const Eigen::Vector3f ambient = shot.ambient.cast<float>();
  glUniform3fv(Uniform(program, "u_ambient"), 1, ambient.data());

  std::vector<float> positions, intensities;
  for (const PointLight& light : shot.lights) {
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(light.position[k]));
    for (int k = 0; k < 3; ++k) intensities.push_back(static_cast<float>(light.intensity[k]));
  }
  const GLsizei light_count = static_cast<GLsizei>(shot.lights.size());
  glUniform1i(Uniform(program, "u_light_count"), light_count);
  if (light_count > 0) {
    glUniform3fv(Uniform(program, "u_light_position"), light_count, positions.data());
    glUniform3fv(Uniform(program, "u_light_intensity"), light_count, intensities.data());
  }
  std::vector<float> fiducials;
  for (const Eigen::Vector3d& p : shot.fiducials) {
    for (int k = 0; k < 3; ++k) fiducials.push_back(static_cast<float>(p[k]));
  }
  const GLsizei fiducial_count = static_cast<GLsizei>(shot.fiducials.size());
  glUniform1i(Uniform(program, "u_fiducial_count"), fiducial_count);
  if (fiducial_count > 0) {
    glUniform3fv(Uniform(program, "u_fiducial"), fiducial_count, fiducials.data());
  }
  glUniform1f(Uniform(program, "u_fiducial_radius"), static_cast<float>(shot.fiducial_radius));
  const Eigen::Matrix3f room = shot.room_from_object.cast<float>();
  glUniformMatrix3fv(Uniform(program, "u_room_from_object"), 1, GL_FALSE, room.data());

  glUniform1i(Uniform(program, "u_surface"), 0);
  gpu_->object.Draw();
  if (gpu_->support) {
    glUniform1i(Uniform(program, "u_surface"), 2);
    gpu_->support->Draw();
  }
  if (shot.cluttered_backdrop) {
    glUniform1i(Uniform(program, "u_surface"), 1);
    gpu_->backdrop.Draw();
  }
  glUseProgram(0);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  gl::CheckErrors("rendering a synthetic shot");
  return target.ReadRgba();
}

}  // namespace ulr
