// Photos for tests that need only that a photo decodes and has texture everywhere:
// uniform noise, reproducible from its seed.
#pragma once

#include <cstdint>
#include <random>

#include "io/image/image.h"

namespace ulr::testkit {

inline Image NoiseImage(int width, int height, uint32_t seed, int channels = 3) {
  Image image(width, height, channels);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (float& v : image.data) v = unit(rng);
  return image;
}

}  // namespace ulr::testkit
