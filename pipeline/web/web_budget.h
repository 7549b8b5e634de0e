// What an export to the web can afford: each setting's download and GPU memory, the
// settings worth measuring within a budget, and the best once measured. GL-free (the
// measuring is web_export.cpp's), so the choice itself is unit-tested.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ulr {

struct WebSetting {
  int texture_size = 0;         // longest side of a view's layer, pixels
  int view_stride = 1;          // every Nth of the bundle's views
  int jpeg_quality = 85;        // of the views' colour, 1..100
  size_t views = 0;             // views kept
  double download_bytes = 0.0;  // the whole folder (estimated until written)
  double gpu_bytes = 0.0;       // views (mipmapped RGBA8) and depth maps (32-bit) in GPU memory
  double psnr_db = 0.0;         // held-out, measured; 0 until then
};

struct WebBudget {
  double download_bytes = 0.0;  // the folder a visitor fetches
  double gpu_bytes = 0.0;       // what the page allocates on the GPU
};

// Texture sizes worth trying up to `largest` (the views' longest side, never upscaled)
// and `cap`, largest first; always at least 16.
std::vector<int> CandidateTextureSizes(int largest, int cap);
// Strides 1, 2, 3, 4, 6, 8, then doubling, up to one view kept of `views`.
std::vector<int> CandidateViewStrides(size_t views);

// Of `estimated` (each with download and GPU bytes filled in), those within the budget
// worth rendering to measure: per view stride the largest texture size that fits at the
// highest JPEG quality that fits it, and where that quality is below the best on offer
// (the budget binds) also the next size down at its own best quality, which may look
// better. Fewest dropped views first, then the larger texture. Empty: none fits.
std::vector<WebSetting> SettingsWorthMeasuring(const std::vector<WebSetting>& estimated, const WebBudget& budget);

// The measured setting with the highest PSNR (a tie: the smaller download); -1 if empty.
int BestMeasured(const std::vector<WebSetting>& measured);

// "1024 px, every 2nd view (66 of 132), JPEG 85".
std::string DescribeWebSetting(const WebSetting& s, size_t bundle_views);

}  // namespace ulr
