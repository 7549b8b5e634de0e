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

  // Each photo's first-pass partners, strongest first, and the weaker pairs apart.
  std::vector<std::vector<std::pair<int, size_t>>> partners(order.size()), weak(order.size());
  for (const VerifiedPair& p : first_pass.pairs) {
    const auto a = index.find(p.image1), b = index.find(p.image2);
    if (a == index.end() || b == index.end() || a->second == b->second) continue;
    auto& lists = p.inliers < options.min_inliers ? weak : partners;
    lists[a->second].push_back({p.inliers, b->second});
    lists[b->second].push_back({p.inliers, a->second});
  }
  std::set<std::pair<size_t, size_t>> chosen;
  const auto add = [&](size_t i, size_t j) {
    return i != j && chosen.insert({std::min(i, j), std::max(i, j)}).second;
  };
  // Ties broken by capture order, so the plan is the same run to run.
  const auto strongest_first = [](std::vector<std::pair<int, size_t>>& list) {
    std::sort(list.begin(), list.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first > y.first : x.second < y.second;
    });
  };
  const auto add_strongest = [&](size_t i, std::vector<std::pair<int, size_t>>& list, int count) {
    strongest_first(list);
    const size_t keep = std::min(list.size(), static_cast<size_t>(std::max(0, count)));
    int added = 0;
    for (size_t k = 0; k < keep; ++k) added += add(i, list[k].second);
    return added;
  };
  const size_t n = order.size();
  const auto add_neighbours = [&](size_t i, int count) {
    int added = 0;
    for (int d = 1; d <= count && static_cast<size_t>(d) < n; ++d) {
      added += add(i, (i + static_cast<size_t>(d)) % n);      // rings close: the last meets the first
      added += add(i, (i + n - static_cast<size_t>(d) % n) % n);
    }
    return added;
  };
  MatchingPlan plan;
  for (size_t i = 0; i < n; ++i) plan.from_view_graph += add_strongest(i, partners[i], options.strongest_partners);
  for (size_t i = 0; i < n; ++i) plan.from_order += add_neighbours(i, options.order_neighbours);
  for (size_t i = 0; i < n; ++i) {
    if (partners[i].size() >= static_cast<size_t>(options.min_partners)) continue;
    plan.second_look.push_back(order[i]);
    plan.from_view_graph += add_strongest(i, weak[i], options.second_look_partners);
    plan.from_order += add_neighbours(i, options.second_look_neighbours);
  }
  for (const auto& [i, j] : chosen) plan.pairs.emplace_back(order[i], order[j]);
  return plan;
}

std::vector<std::pair<std::string, std::string>> EveryPairForTheStillStarved(
    const std::vector<std::string>& photos, const ColmapViewGraph& matched, MatchingPlan& plan,
    const MatchingPlanOptions& options) {
  std::map<std::string, int> partners;
  for (const VerifiedPair& p : matched.pairs) {
    if (p.inliers < options.min_inliers || p.image1 == p.image2) continue;
    ++partners[p.image1];
    ++partners[p.image2];
  }
  std::set<std::pair<std::string, std::string>> planned;
  for (const auto& [a, b] : plan.pairs) planned.insert({std::min(a, b), std::max(a, b)});
  std::vector<std::pair<std::string, std::string>> added;
  for (const std::string& starved : plan.second_look) {
    if (partners[starved] >= options.min_partners) continue;
    ++plan.isolated_photos;
    for (const std::string& other : photos) {
      if (other == starved || !planned.insert({std::min(other, starved), std::max(other, starved)}).second) continue;
      added.emplace_back(starved, other);
    }
  }
  plan.pairs.insert(plan.pairs.end(), added.begin(), added.end());
  return added;
}

std::string MatchingPlan::Describe(size_t photos) const {
  const size_t all = photos * (photos > 0 ? photos - 1 : 0) / 2;
  std::string looks;
  if (!second_look.empty()) {
    looks = StrCat(", ", second_look.size(), " photos with too few first-pass partners given a second look (",
                   isolated_photos, " of them then with every photo)");
  }
  return StrCat(pairs.size(), " of ", all, " pairs (", from_view_graph, " strongest in a first pass, ", from_order,
                " more by capture order", looks, ")");
}

std::string PairListText(const MatchingPlan& plan) {
  std::string text;
  for (const auto& [a, b] : plan.pairs) text += a + " " + b + "\n";
  return text;
}

}  // namespace ulr
