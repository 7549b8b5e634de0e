// Which photo pairs to match with the full feature budget. Exhaustive matching costs
// pairs x features^2 (COLMAP 3.8 on CPU: about 8 ms + 81 ns x features^2 a pair on these
// 2 cores, docs/benchmarks.md); most pairs of an object capture cannot overlap. A cheap
// first pass (a few hundred features per photo, every pair) gives the view graph; each
// photo is then fully matched only with its strongest partners in it and its neighbours
// in capture order. A photo the first pass found nearly no partner for (glossy, plain)
// gets a second, stronger look: its full features matched with its weak first-pass
// partners (below the inlier count that makes a partner) and more of its capture-order
// neighbours; only a photo that still has too few partners then is matched with every
// photo.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/colmap/colmap_database.h"

namespace ulr {

struct MatchingPlanOptions {
  int strongest_partners = 12;  // per photo: its partners with the most first-pass inliers
  int order_neighbours = 2;     // per photo: this many before and after it in capture order
  int min_partners = 3;         // fewer first-pass partners than this: a second look
  int min_inliers = 15;         // first-pass pairs with fewer inliers do not count as partners
  int second_look_partners = 36;  // a second look: this many of its weak first-pass partners, strongest first
  int second_look_neighbours = 6; // ... and this many before and after it in capture order
};

struct MatchingPlan {
  std::vector<std::pair<std::string, std::string>> pairs;  // each pair once, names as given
  int from_view_graph = 0;  // pairs chosen by first-pass strength
  int from_order = 0;       // pairs added by capture order only
  std::vector<std::string> second_look;  // photos given a second look (in capture order)
  int isolated_photos = 0;  // photos matched with every photo after their second look
  std::string Describe(size_t photos) const;  // for the summary
};

// `photos` in capture order (EXIF time or NaturalLess of their names: the order-neighbour
// pairs follow it); `first_pass` from the cheap pass.
MatchingPlan PlanMatchingPairs(const std::vector<std::string>& photos, const ColmapViewGraph& first_pass,
                               const MatchingPlanOptions& options = {});

// File-name order as a person reads it: digit runs compare as numbers (IMG_9 < IMG_10).
bool NaturalLess(const std::string& a, const std::string& b);

// After the planned pairs were matched with the full features (`matched`: that view
// graph), the photos of the plan's second look that still have fewer than min_partners
// partners, each with every photo it was not matched with yet: the last resort. Counts
// them in plan.isolated_photos and appends their pairs to plan.pairs; returns the new
// pairs alone.
std::vector<std::pair<std::string, std::string>> EveryPairForTheStillStarved(
    const std::vector<std::string>& photos, const ColmapViewGraph& matched, MatchingPlan& plan,
    const MatchingPlanOptions& options = {});

// COLMAP's matches_importer pair list: "NAME1 NAME2" per line.
std::string PairListText(const MatchingPlan& plan);

}  // namespace ulr
