// Order statistics the pipeline reports and decides by.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include <unsupported/Eigen/SpecialFunctions>

namespace ulr {

// The median (for an even count, the upper of the two middle values); 0 for none.
inline double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The expected k-th lowest (1-based) of n draws from a standard normal distribution, by
// Blom's approximation (Phi^-1((k - 3/8) / (n + 1/4)), within 0.03 of the exact value
// for every n): how far below the mean the k-th lowest of n noisy measurements falls,
// in standard deviations. 0 for n < 1 or k outside [1, n].
inline double ExpectedNormalOrderStatistic(int k, int n) {
  if (n < 1 || k < 1 || k > n) return 0.0;
  return Eigen::numext::ndtri((k - 0.375) / (n + 0.25));
}

}  // namespace ulr
