// The blend's vocabulary: every name round-trips, every range is checked, NaN included.
#include "render/lumigraph/blend_settings.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "io/core/error.h"

namespace ulr {
namespace {

std::string ErrorOf(const BlendSettings& s) {
  try {
    s.Check();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BlendSettings, TheDefaultsPassAndEachFieldOutOfRangeIsNamed) {
  EXPECT_EQ(ErrorOf({}), "");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::function<void(BlendSettings&)>, std::string>> spoiled = {
      {[&](BlendSettings& s) { s.alpha = nan; }, "--alpha:"},
      {[](BlendSettings& s) { s.alpha = 0.5; }, "--alpha:"},
      {[](BlendSettings& s) { s.k = 17; }, "--k:"},
      {[&](BlendSettings& s) { s.depth_epsilon = nan; }, "--depth-tolerance:"},
      {[](BlendSettings& s) { s.border_fade = 0.6; }, "--border-fade:"},
      {[](BlendSettings& s) { s.max_dropped_weight = -0.1; }, "--max-dropped-weight:"},
      {[](BlendSettings& s) { s.selection_tile = 3; }, "--selection-tile:"},
  };
  for (const auto& [spoil, named] : spoiled) {
    BlendSettings s;
    spoil(s);
    EXPECT_EQ(ErrorOf(s).rfind(named, 0), 0u) << named << ": " << ErrorOf(s);
  }
  BlendSettings no_selection;
  no_selection.selection_tile = 0;
  EXPECT_EQ(ErrorOf(no_selection), "");

  LumigraphLoadOptions load;
  EXPECT_NO_THROW(load.Check());
  load.gpu_memory_mib = nan;
  EXPECT_THROW(load.Check(), Error);
  load = {};
  load.view_stride = 0;
  EXPECT_THROW(load.Check(), Error);
}

TEST(BlendSettings, EveryModeAndFallbackNameRoundTrips) {
  for (BlendMode m : {BlendMode::kImproved, BlendMode::kBuehler, BlendMode::kDiffuse}) {
    EXPECT_EQ(ParseBlendMode(BlendModeName(m)), m);
  }
  for (Fallback f : {Fallback::kNearestView, Fallback::kMeshColor, Fallback::kTransparent}) {
    EXPECT_EQ(ParseFallback(FallbackName(f)), f);
  }
  EXPECT_EQ(ParseBlendMode("ulr"), BlendMode::kImproved);
  try {
    ParseBlendMode("sharp");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(improved, buehler, diffuse)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseFallback("black"), Error);
}

TEST(BlendSettings, TheCommandLineNamesWhatDiffersFromTheDefaultsExactly) {
  EXPECT_EQ(BlendCommandLine({}, {}), "");
  BlendSettings b;
  b.mode = BlendMode::kBuehler;
  b.k = 6;
  b.occlusion = false;
  b.max_dropped_weight = 0.001;
  b.alpha = 1.0 / 3.0;
  LumigraphLoadOptions load;
  load.texture_size = 512;
  EXPECT_EQ(BlendCommandLine(b, load),
            " --mode buehler --alpha 0.3333333333333333 --k 6 --no-occlusion --max-dropped-weight 0.001"
            " --texture-size 512");
  BlendSettings fallback;
  fallback.fallback = Fallback::kTransparent;
  fallback.selection_tile = 0;
  EXPECT_EQ(BlendCommandLine(fallback, {}), " --fallback transparent --selection-tile 0");
}

}  // namespace
}  // namespace ulr
