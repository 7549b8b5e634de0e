#include "render/lumigraph/blend_settings.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "io/core/error.h"

namespace ulr {

// Written as !(in range), so that NaN fails too.
void BlendSettings::Check() const {
  if (alpha != 0.0 && !(alpha >= 1.0 && alpha <= 1e4)) throw Error("--alpha: must be in [1, 10000] (or 0 for automatic)");
  if (k < 1 || k > 16) throw Error("--k: must be 1..16");
  if (!(depth_epsilon >= 0.0 && depth_epsilon <= 0.5)) {
    throw Error(StrCat("--depth-tolerance: must be in [0, 0.5] (a share of the depth), not ", depth_epsilon));
  }
  if (!(border_fade >= 0.0 && border_fade <= 0.5)) {
    throw Error(StrCat("--border-fade: must be in [0, 0.5] (a share of the view's short side), not ", border_fade));
  }
  if (!(max_dropped_weight >= 0.0 && max_dropped_weight <= 0.5)) {
    throw Error(StrCat("--max-dropped-weight: must be in [0, 0.5] (a share of a pixel's weight), not ",
                       max_dropped_weight));
  }
  if (selection_tile != 0 && (selection_tile < 4 || selection_tile > 256)) {
    throw Error(StrCat("--selection-tile: must be 0 (no selection) or 4..256 pixels, not ", selection_tile));
  }
}

void LumigraphLoadOptions::Check() const {
  if (texture_size < 16 || texture_size > 16384) throw Error("--texture-size: 16..16384");
  if (view_stride < 1 || view_stride > 1000) throw Error("--view-stride: 1..1000");
  if (!(gpu_memory_mib > 0 && std::isfinite(gpu_memory_mib))) {
    throw Error("--gpu-memory: must be a finite number of MiB above 0");
  }
}

BlendMode ParseBlendMode(const std::string& name) {
  if (name == "improved" || name == "ulr") return BlendMode::kImproved;
  if (name == "buehler") return BlendMode::kBuehler;
  if (name == "diffuse") return BlendMode::kDiffuse;
  throw Error(StrCat("--mode: unknown blending mode '", name, "' (improved, buehler, diffuse)"));
}

std::string BlendModeName(BlendMode mode) {
  switch (mode) {
    case BlendMode::kImproved: return "improved";
    case BlendMode::kBuehler: return "buehler";
    case BlendMode::kDiffuse: return "diffuse";
  }
  return "?";
}

Fallback ParseFallback(const std::string& name) {
  if (name == "nearest") return Fallback::kNearestView;
  if (name == "mesh") return Fallback::kMeshColor;
  if (name == "transparent") return Fallback::kTransparent;
  throw Error(StrCat("--fallback: unknown '", name, "' (nearest, mesh, transparent)"));
}

std::string FallbackName(Fallback fallback) {
  switch (fallback) {
    case Fallback::kNearestView: return "nearest";
    case Fallback::kMeshColor: return "mesh";
    case Fallback::kTransparent: return "transparent";
  }
  return "?";
}

namespace {

// The shortest decimal that reads back as `value`.
std::string Exactly(double value) {
  char text[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

}  // namespace

std::string BlendCommandLine(const BlendSettings& blend, const LumigraphLoadOptions& load) {
  const BlendSettings b0;
  const LumigraphLoadOptions l0;
  std::string line;
  const auto add = [&](bool differs, const char* option, const std::string& value) {
    if (differs) line += StrCat(" ", option, value.empty() ? "" : " ", value);
  };
  add(blend.mode != b0.mode, "--mode", BlendModeName(blend.mode));
  add(blend.alpha != b0.alpha, "--alpha", Exactly(blend.alpha));
  add(blend.k != b0.k, "--k", std::to_string(blend.k));
  add(!blend.occlusion && b0.occlusion, "--no-occlusion", "");
  add(blend.depth_epsilon != b0.depth_epsilon, "--depth-tolerance", Exactly(blend.depth_epsilon));
  add(blend.border_fade != b0.border_fade, "--border-fade", Exactly(blend.border_fade));
  add(blend.fallback != b0.fallback, "--fallback", FallbackName(blend.fallback));
  add(blend.max_dropped_weight != b0.max_dropped_weight, "--max-dropped-weight", Exactly(blend.max_dropped_weight));
  add(blend.selection_tile != b0.selection_tile, "--selection-tile", std::to_string(blend.selection_tile));
  add(load.texture_size != l0.texture_size, "--texture-size", std::to_string(load.texture_size));
  add(load.view_stride != l0.view_stride, "--view-stride", std::to_string(load.view_stride));
  add(load.gpu_memory_mib != l0.gpu_memory_mib, "--gpu-memory", Exactly(load.gpu_memory_mib));
  return line;
}

}  // namespace ulr
