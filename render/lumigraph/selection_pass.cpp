#include "render/lumigraph/selection_pass.h"

#include <chrono>

#include <Eigen/LU>

namespace ulr {

void SelectionPass::Run(const GeometryBuffer& target, const Eigen::Matrix4d& clip_from_frame,
                        const Eigen::Vector3d& eye, const TileSelectionSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  target.ReadDepth(depth_);
  drawn_pixels_ = 0;
  for (const float d : depth_) drawn_pixels_ += d < 1.0f ? 1 : 0;
  const int tile = settings.tile_size;
  const int tiles_x = (target.width() + tile - 1) / tile;
  const int tiles_y = (target.height() + tile - 1) / tile;
  const std::vector<TileBall> balls =
      TileBalls(depth_, target.width(), target.height(), tile, clip_from_frame.inverse());
  SelectTileViews(balls, tiles_x, tiles_y, views_, eye, settings, lists_);
  tiles_.Upload(lists_.tiles.data(), lists_.tiles.size() * sizeof(TileList));
  entries_.resize(lists_.views.size());
  for (size_t j = 0; j < entries_.size(); ++j) entries_[j] = {lists_.views[j], lists_.log_rest[j]};
  indices_.Upload(entries_.data(), entries_.size() * sizeof(Entry));
  cpu_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void SelectionPass::Bind() {
  tiles_.BindStorage(1);
  indices_.BindStorage(2);
  if (!counts_) {
    counts_ = gl::CreateBuffer();
    glNamedBufferStorage(counts_.id(), sizeof(uint32_t), nullptr, GL_DYNAMIC_STORAGE_BIT);
  }
  const uint32_t zero[1] = {0};
  glNamedBufferSubData(counts_.id(), 0, sizeof(zero), zero);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, counts_.id());
}

std::pair<uint64_t, uint32_t> SelectionPass::PixelCounts() const {
  uint32_t fallback = 0;
  if (counts_) glGetNamedBufferSubData(counts_.id(), 0, sizeof(fallback), &fallback);
  return {drawn_pixels_, fallback};
}

}  // namespace ulr
