// A bundle preview: the mesh textured from the single source view nearest the viewer.
// The lumigraph renderer blends all views; this one exists to check a bundle quickly.
#pragma once

#include <filesystem>
#include <memory>

#include "io/bundle/bundle.h"
#include "io/image/image.h"

namespace ulr {

class NearestViewRenderer {
 public:
  // Needs a current GL 4.5 context for its whole life. Reads view images on demand.
  NearestViewRenderer(const Bundle& bundle, std::filesystem::path bundle_directory);
  ~NearestViewRenderer();

  // The view whose direction from the scene centre is closest to the viewer's.
  int NearestView(const Rigid3& cam_from_local) const;

  // RGBA float: linear colour, alpha 1 where the mesh is.
  Image Render(const PinholeCamera& camera, const Rigid3& cam_from_local);

 private:
  struct Gpu;
  const Bundle& bundle_;
  std::filesystem::path directory_;
  std::unique_ptr<Gpu> gpu_;
};

}  // namespace ulr
