// Where the photographer stands: Berrier et al.'s capture pattern and its smaller
// presets, plus held-out test views placed off the pattern.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ulr {

// One ring of photos around the object at a fixed elevation.
struct CaptureRing {
  double elevation_deg;  // 0 = eye level, positive above
  double step_deg;       // azimuth step between photos
};

struct CaptureStation {
  double azimuth_deg;
  double elevation_deg;
  double distance_scale;  // 1 = the preset's camera distance
  int ring;               // index into the pattern's rings; -1 for test views
};

struct CapturePreset {
  std::string name;
  std::vector<CaptureRing> rings;
  int width;          // photo size, pixels
  int height;
  int supersampling;  // samples per pixel along each axis
  int test_views;     // held-out views off the pattern
  std::string description;
};

// "paper": Berrier et al.'s pattern (5 rings, 10 degree steps, 30 on the highest and
// lowest ring: 132 photos, 1024x768); "ci": 66 photos at 320x240; "sparse": one ring of
// 12 at 256x192; "dense": 297 photos on 7 rings at 320x240 (benchmarks); "tiny": 9
// photos at 128x96 for unit tests.
const CapturePreset& FindCapturePreset(const std::string& name);
const std::vector<CapturePreset>& CapturePresets();

// Photos ring by ring, azimuth increasing. Rings start at azimuth 0.
std::vector<CaptureStation> PhotoStations(const std::vector<CaptureRing>& rings);

// `count` test views between rings and between steps, seeded: each at a random
// elevation midway between two rings (or +-half a step off a single ring), an azimuth
// half a step off the ring's grid plus jitter, and a distance within +-10%.
std::vector<CaptureStation> TestStations(const std::vector<CaptureRing>& rings, int count,
                                         uint64_t seed);

}  // namespace ulr
