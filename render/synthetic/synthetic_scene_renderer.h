// Draws a synthetic captured scene: an object with a procedural physically based
// material under point lights, in front of a plain or cluttered backdrop. This is
// the "camera" of `ulr synth`; the lumigraph renderer never uses it.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/mesh.h"
#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"
#include "io/image/image.h"

namespace ulr {

enum class SyntheticMaterial : int {
  kPatinatedMetal = 0,  // glossy bronze under a worn patina: specular highlights
  kMatteStone = 1,      // Lambertian, no highlights
  kFiducials = 2,       // unlit white dots at known points on black (tests)
  kReliefGold = 3,      // the collar: polished gold bands between engraved ones (few SIFT points on the polish)
};

struct SyntheticLook {
  SyntheticMaterial material = SyntheticMaterial::kPatinatedMetal;
  uint32_t seed = 1;                       // texture pattern
  double texture_scale = 3.0;              // texture features per unit length
  double roughness = 0.22;                 // GGX roughness of the bare metal
  Eigen::Vector3d metal_f0{0.95, 0.64, 0.54};  // bronze/copper reflectance
};

struct PointLight {
  Eigen::Vector3d position;   // object frame
  Eigen::Vector3d intensity;  // linear RGB radiant intensity
};

struct SyntheticShot {
  PinholeCamera camera;
  Rigid3 cam_from_object;
  std::vector<PointLight> lights;            // at most 8
  Eigen::Vector3d ambient{0.02, 0.02, 0.02}; // uniform ambient radiance
  Eigen::Vector3d background{0, 0, 0};       // linear radiance where nothing is drawn
  bool cluttered_backdrop = false;           // textured sphere around the scene
  // Orientation of the room (backdrop and the environment metal mirrors): fixed in the
  // object frame when the camera moves, turning with the camera on a turntable.
  Eigen::Matrix3d room_from_object = Eigen::Matrix3d::Identity();
  double near = 0.05;
  double far = 100.0;
  std::vector<Eigen::Vector3d> fiducials;    // with SyntheticMaterial::kFiducials, at most 16
  double fiducial_radius = 0.01;
};

class SyntheticSceneRenderer {
 public:
  // Needs a current GL 4.5 context for its whole life. The backdrop sphere has
  // radius `backdrop_radius` around the object-frame origin. `support` (may be empty):
  // what the object stands on (a museum's stand), lit and matte, seen and occluding
  // like the object but outside its mask (alpha 0), as a dataset's masks leave it out.
  SyntheticSceneRenderer(const TriangleMesh& object, const SyntheticLook& look, double backdrop_radius,
                         const TriangleMesh& support = {});
  ~SyntheticSceneRenderer();

  // RGBA float image of the shot's size: rgb linear radiance, alpha object coverage.
  Image Render(const SyntheticShot& shot);

 private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  SyntheticLook look_;
};

}  // namespace ulr
