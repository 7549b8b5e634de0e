// A mask less its one-pixel silhouette band, for comparing pictures where a pixel on
// the edge can go either way: photo pixels there mix object and background
// (anti-aliasing), and two rasterizers round a silhouette pixel the edge crosses near its
// centre differently (their sub-pixel precisions differ). Everything inside is compared.
#pragma once

#include "io/image/image.h"

namespace ulr::testkit {

inline Image Interior(const Image& mask) {
  Image out(mask.width, mask.height, 1);
  for (int y = 1; y + 1 < mask.height; ++y) {
    for (int x = 1; x + 1 < mask.width; ++x) {
      bool inside = true;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) inside = inside && mask.at(x + dx, y + dy, 0) > 0.5f;
      }
      out.at(x, y, 0) = inside ? 1.0f : 0.0f;
    }
  }
  return out;
}

}  // namespace ulr::testkit
