#include "pipeline/web/web_budget.h"

#include <algorithm>
#include <map>

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {

std::vector<int> CandidateTextureSizes(int largest, int cap) {
  const int top = std::max(16, std::min(largest, cap));
  std::vector<int> sizes = {top};
  for (const int s : {4096, 3072, 2048, 1536, 1024, 768, 512, 384, 256, 192, 128, 96, 64, 48, 32, 16}) {
    if (s < top) sizes.push_back(s);
  }
  return sizes;
}

std::vector<int> CandidateViewStrides(size_t views) {
  std::vector<int> strides;
  for (const int s : {1, 2, 3, 4, 6, 8}) {
    if (static_cast<size_t>(s) <= std::max<size_t>(views, 1)) strides.push_back(s);
  }
  for (size_t s = 16; s < views; s *= 2) strides.push_back(static_cast<int>(s));
  if (views > 8 && static_cast<size_t>(strides.back()) < views) strides.push_back(static_cast<int>(views));
  return strides;
}

std::vector<WebSetting> SettingsWorthMeasuring(const std::vector<WebSetting>& estimated, const WebBudget& budget) {
  // stride -> texture size -> the best-quality setting that fits.
  std::map<int, std::map<int, WebSetting, std::greater<>>> fits;
  int best_quality = 0;
  for (const WebSetting& s : estimated) best_quality = std::max(best_quality, s.jpeg_quality);
  for (const WebSetting& s : estimated) {
    if (s.download_bytes > budget.download_bytes || s.gpu_bytes > budget.gpu_bytes) continue;
    auto [it, added] = fits[s.view_stride].try_emplace(s.texture_size, s);
    if (!added && s.jpeg_quality > it->second.jpeg_quality) it->second = s;
  }
  std::vector<WebSetting> worth;
  for (const auto& [stride, by_size] : fits) {
    auto it = by_size.begin();
    worth.push_back(it->second);
    if (it->second.jpeg_quality < best_quality && ++it != by_size.end()) worth.push_back(it->second);
  }
  return worth;  // the map's order: stride ascending, then texture size descending
}

int BestMeasured(const std::vector<WebSetting>& measured) {
  int best = -1;
  for (size_t i = 0; i < measured.size(); ++i) {
    const WebSetting& s = measured[i];
    if (best < 0) {
      best = static_cast<int>(i);
      continue;
    }
    const WebSetting& b = measured[static_cast<size_t>(best)];
    if (s.psnr_db > b.psnr_db || (s.psnr_db == b.psnr_db && s.download_bytes < b.download_bytes)) {
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::string DescribeWebSetting(const WebSetting& s, size_t bundle_views) {
  const int n = s.view_stride;
  const char* suffix = (n % 100 >= 11 && n % 100 <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  const std::string which = n == 1 ? "every view" : StrCat("every ", n, suffix, " view");
  return StrCat(s.texture_size, " px, ", which, " (", s.views, " of ", bundle_views, "), JPEG ", s.jpeg_quality);
}

}  // namespace ulr
