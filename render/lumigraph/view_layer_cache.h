// The layers of a bundle's views, made once and kept: every renderer built over the same
// bundle and texture size (export-web's and bench's sweeps, the proxy choice's two
// candidates) then reads, resizes and premultiplies each photo once, not once per renderer.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "io/bundle/bundle.h"

namespace ulr {

class ViewLayerCache {
 public:
  // Keeps at most `budget_bytes` of layers; beyond it the oldest are dropped (and made
  // again when asked for).
  explicit ViewLayerCache(double budget_bytes = 1024.0 * 1024.0 * 1024.0) : budget_bytes_(budget_bytes) {}

  // ViewLayerBytes of `view` (its photo and mask under `directory`) at `content` in a
  // layer_width x layer_height layer, from the cache or made and kept.
  std::vector<uint8_t> Layer(const std::filesystem::path& directory, const BundleView& view, Eigen::Vector2i content,
                             int layer_width, int layer_height);

  size_t made() const { return made_; }  // layers made (not found in the cache)
  size_t kept_bytes() const { return kept_bytes_; }

 private:
  // image, mask, content, layer size, gain
  using Key = std::tuple<std::string, std::string, int, int, int, int, double, double, double>;
  double budget_bytes_;
  std::map<Key, std::vector<uint8_t>> layers_;
  std::deque<Key> order_;  // oldest first
  size_t kept_bytes_ = 0;
  size_t made_ = 0;
};

}  // namespace ulr
