// The small synthetic scene the importer tests share: 12 photos (256 px) of the jug on
// one ring through an OPENCV lens, noise-free, 2 test views. The photos are distorted;
// the ground-truth bundle beside them is not.
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/synth/synth.h"
#include "tests/shared_scene.h"

namespace ulr::testkit {

// `preset`'s capture pattern at 256 px through an OPENCV lens, noise-free, 2 test views,
// shared under `name`.
inline std::filesystem::path LensScene(const std::string& name = "lens", const std::string& preset = "sparse") {
  SynthOptions o;
  o.preset = preset;
  o.width = 256;
  o.noise = 0.0;
  o.distortion = "opencv";
  o.test_views = 2;
  return SharedScene(name, o);
}

}  // namespace ulr::testkit
