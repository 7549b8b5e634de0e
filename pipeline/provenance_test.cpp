#include "pipeline/provenance.h"

#include <gtest/gtest.h>

namespace ulr {
namespace {

TEST(Provenance, ACommandRecordsItselfThisVersionAndItsOptionsInItsOwnOrder) {
  const Provenance p = CommandProvenance("ulr test", {"in/photos"}, R"({"z": 1, "a": "two"})", {{"colmap", "3.8"}});
  EXPECT_EQ(p.command, "ulr test");
  EXPECT_EQ(p.ulr_version, ULR_VERSION);
  EXPECT_FALSE(p.ulr_version.empty());
  EXPECT_EQ(p.inputs, std::vector<std::string>{"in/photos"});
  EXPECT_EQ(p.versions.at("colmap"), "3.8");
  EXPECT_EQ(p.options_json, R"({"z": 1, "a": "two"})");
}

TEST(Provenance, ALaterStageRecordsWhatItDecidedKeepingTheRest) {
  Provenance p = CommandProvenance("ulr test", {}, R"({"proxy":"poisson","photos":66})");
  RecordOption(p, "proxy", "visibility");
  RecordOption(p, "surface_choice", "visibility, by 9 photos");
  const nlohmann::json options = nlohmann::json::parse(p.options_json);
  EXPECT_EQ(options.at("proxy"), "visibility");
  EXPECT_EQ(options.at("photos"), 66);
  EXPECT_EQ(options.at("surface_choice"), "visibility, by 9 photos");
  Provenance empty;
  RecordOption(empty, "refinement", "not run");
  EXPECT_EQ(nlohmann::json::parse(empty.options_json).at("refinement"), "not run");
}

}  // namespace
}  // namespace ulr
