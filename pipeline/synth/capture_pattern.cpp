#include "pipeline/synth/capture_pattern.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "io/core/error.h"

namespace ulr {

const std::vector<CapturePreset>& CapturePresets() {
  static const std::vector<CapturePreset> presets = {
      {"paper",
       {{-45.0, 30.0}, {-22.5, 10.0}, {0.0, 10.0}, {22.5, 10.0}, {45.0, 30.0}},
       1024, 768, 3, 16,
       "Berrier et al.'s pattern: 5 rings, 10 deg steps, 30 deg on the top and bottom ring"},
      {"ci",
       {{-45.0, 60.0}, {-22.5, 20.0}, {0.0, 20.0}, {22.5, 20.0}, {45.0, 60.0}},
       320, 240, 3, 8,
       "the paper's 5 rings at double the steps, small photos: fast enough for CI"},
      {"sparse", {{10.0, 30.0}}, 256, 192, 3, 4, "one ring of 12 photos: a sparse light field"},
      {"dense",
       {{-60.0, 10.0}, {-40.0, 8.0}, {-20.0, 8.0}, {0.0, 8.0}, {20.0, 8.0}, {40.0, 8.0}, {60.0, 10.0}},
       320, 240, 2, 8, "7 rings, 297 photos: the upper end of what heritage captures hold"},
      {"tiny", {{0.0, 60.0}, {35.0, 120.0}}, 128, 96, 2, 2, "9 photos at 128x96, for unit tests"},
      {"large", {{0.0, 20.0}, {35.0, 60.0}}, 4000, 3000, 1, 4,
       "24 photos at 4000x3000 (12 MP, a camera's size): memory and time of big photos"},
  };
  return presets;
}

const CapturePreset& FindCapturePreset(const std::string& name) {
  for (const CapturePreset& preset : CapturePresets()) {
    if (preset.name == name) return preset;
  }
  std::string names;
  for (const CapturePreset& preset : CapturePresets()) names += " " + preset.name;
  throw Error(StrCat("unknown capture preset '", name, "' (choose one of:", names, ")"));
}

std::vector<CaptureStation> PhotoStations(const std::vector<CaptureRing>& rings) {
  std::vector<CaptureStation> stations;
  for (size_t r = 0; r < rings.size(); ++r) {
    const int count = static_cast<int>(std::lround(360.0 / rings[r].step_deg));
    for (int k = 0; k < count; ++k) {
      stations.push_back({k * rings[r].step_deg, rings[r].elevation_deg, 1.0, static_cast<int>(r)});
    }
  }
  return stations;
}

std::vector<CaptureStation> TestStations(const std::vector<CaptureRing>& rings, int count,
                                         uint64_t seed) {
  std::vector<CaptureStation> stations;
  if (rings.empty() || count <= 0) return stations;
  // A stream of its own, so changing the number of photos does not move test views.
  std::mt19937_64 rng(seed ^ 0x7e57'7e57'7e57'7e57ull);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<CaptureRing> sorted = rings;
  std::sort(sorted.begin(), sorted.end(),
            [](const CaptureRing& a, const CaptureRing& b) { return a.elevation_deg < b.elevation_deg; });
  for (int i = 0; i < count; ++i) {
    double elevation, step;
    if (sorted.size() == 1) {
      step = sorted[0].step_deg;
      elevation = sorted[0].elevation_deg + (i % 2 == 0 ? 0.5 : -0.5) * std::min(step, 20.0);
    } else {
      // Cycle through the gaps between rings, so every gap gets test views.
      const size_t gap = static_cast<size_t>(i) % (sorted.size() - 1);
      elevation = 0.5 * (sorted[gap].elevation_deg + sorted[gap + 1].elevation_deg);
      step = std::max(sorted[gap].step_deg, sorted[gap + 1].step_deg);
    }
    const double k = std::floor(unit(rng) * 360.0 / step);
    const double azimuth = std::fmod((k + 0.5 + 0.3 * (unit(rng) - 0.5)) * step, 360.0);
    const double distance = 0.9 + 0.2 * unit(rng);
    stations.push_back({azimuth, elevation, distance, -1});
  }
  return stations;
}

}  // namespace ulr
