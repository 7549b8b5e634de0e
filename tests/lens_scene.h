// The small synthetic scene the importer tests share: 12 photos (256 px) of the jug on
// one ring through an OPENCV lens, noise-free, 2 test views. The photos are distorted;
// the ground-truth bundle beside them is not.
#pragma once

#include <filesystem>

#include "pipeline/synth/synth.h"
#include "tests/shared_scene.h"

namespace ulr::testkit {

inline std::filesystem::path LensScene() {
  SynthOptions o;
  o.preset = "sparse";
  o.width = 256;
  o.noise = 0.0;
  o.distortion = "opencv";
  o.test_views = 2;
  return SharedScene("lens", o);
}

}  // namespace ulr::testkit
