#include "pipeline/colmap/matching_plan.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "io/core/error.h"

namespace ulr {

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      size_t ei = i, ej = j;
      while (ei < a.size() && digit(a[ei])) ++ei;
      while (ej < b.size() && digit(b[ej])) ++ej;
      // Compare as numbers without converting (any length): skip leading zeros, then by
      // length, then digit by digit.
      size_t si = i, sj = j;
      while (si + 1 < ei && a[si] == '0') ++si;
      while (sj + 1 < ej && b[sj] == '0') ++sj;
      if (ei - si != ej - sj) return ei - si < ej - sj;
      const int c = a.compare(si, ei - si, b, sj, ej - sj);
      if (c != 0) return c < 0;
      if (ei - i != ej - j) return ei - i < ej - j;  // 007 after 7: an order, not equality
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

MatchingPlan PlanMatchingPairs(const std::vector<std::string>& photos, const ColmapViewGraph& first_pass,
                               const MatchingPlanOptions& options) {
  const std::vector<std::string>& order = photos;
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < order.size(); ++i) index[order[i]] = i;

  // Each photo's first-pass partners, strongest first.
  std::vector<std::vector<std::pair<int, size_t>>> partners(order.size());
  for (const VerifiedPair& p : first_pass.pairs) {
    const auto a = index.find(p.image1), b = index.find(p.image2);
    if (a == index.end() || b == index.end() || a->second == b->second || p.inliers < options.min_inliers) continue;
    partners[a->second].push_back({p.inliers, b->second});
    partners[b->second].push_back({p.inliers, a->second});
  }
  std::set<std::pair<size_t, size_t>> chosen;
  const auto add = [&](size_t i, size_t j) {
    return i != j && chosen.insert({std::min(i, j), std::max(i, j)}).second;
  };
  MatchingPlan plan;
  for (size_t i = 0; i < order.size(); ++i) {
    auto& list = partners[i];
    // Ties broken by capture order, so the plan is the same run to run.
    std::sort(list.begin(), list.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first > y.first : x.second < y.second;
    });
    const size_t keep = std::min(list.size(), static_cast<size_t>(std::max(0, options.strongest_partners)));
    for (size_t k = 0; k < keep; ++k) plan.from_view_graph += add(i, list[k].second);
  }
  const size_t n = order.size();
  for (size_t i = 0; i < n; ++i) {
    for (int d = 1; d <= options.order_neighbours && static_cast<size_t>(d) < n; ++d) {
      plan.from_order += add(i, (i + static_cast<size_t>(d)) % n);  // rings close: the last meets the first
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (partners[i].size() >= static_cast<size_t>(options.min_partners)) continue;
    ++plan.isolated_photos;
    for (size_t j = 0; j < n; ++j) add(i, j);
  }
  for (const auto& [i, j] : chosen) plan.pairs.emplace_back(order[i], order[j]);
  return plan;
}

std::string MatchingPlan::Describe(size_t photos) const {
  const size_t all = photos * (photos > 0 ? photos - 1 : 0) / 2;
  return StrCat(pairs.size(), " of ", all, " pairs (", from_view_graph, " strongest in a first pass, ", from_order,
                " more by capture order", isolated_photos ? StrCat(", ", isolated_photos, " photos with every photo")
                                                          : std::string(), ")");
}

std::string PairListText(const MatchingPlan& plan) {
  std::string text;
  for (const auto& [a, b] : plan.pairs) text += a + " " + b + "\n";
  return text;
}

}  // namespace ulr
