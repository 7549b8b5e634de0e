// Order statistics the pipeline reports and decides by.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace ulr {

// The median (for an even count, the upper of the two middle values); 0 for none.
inline double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace ulr
