#include "render/lumigraph/view_layer_cache.h"

#include <algorithm>

#include "render/lumigraph/view_layers.h"

namespace ulr {

std::vector<uint8_t> ViewLayerCache::Layer(const std::filesystem::path& directory, const BundleView& view,
                                           Eigen::Vector2i content, int layer_width, int layer_height) {
  const Key key{(directory / view.image).lexically_normal().string(),
                view.mask.empty() ? std::string() : (directory / view.mask).lexically_normal().string(), content.x(),
                content.y(), layer_width, layer_height, view.gain.x(), view.gain.y(), view.gain.z()};
  if (const auto found = layers_.find(key); found != layers_.end()) return found->second;
  std::vector<uint8_t> bytes = ReadViewLayer(directory, view, content, layer_width, layer_height);
  ++made_;
  if (static_cast<double>(bytes.size()) > budget_bytes_) return bytes;
  while (!order_.empty() && static_cast<double>(kept_bytes_ + bytes.size()) > budget_bytes_) {
    kept_bytes_ -= layers_.at(order_.front()).size();
    layers_.erase(order_.front());
    order_.pop_front();
  }
  kept_bytes_ += bytes.size();
  order_.push_back(key);
  return layers_.emplace(key, std::move(bytes)).first->second;
}

}  // namespace ulr
