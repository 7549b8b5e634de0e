// The dense route's plumbing, against a stand-in for a CUDA build of colmap (this
// machine's COLMAP has no CUDA): the commands in order, their workspace, the cloud read.
#include "pipeline/colmap/dense_stereo.h"

#include <gtest/gtest.h>

#include <fstream>

#include "io/core/error.h"
#include "io/ply/ply.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

TEST(DenseStereo, RefusesACudalessColmap) {
  ColmapInstallation colmap;
  colmap.executable = "/usr/bin/colmap";
  colmap.version = "3.8";
  colmap.cuda = false;
  try {
    DenseStereoPoints(colmap, "/nowhere", "/nowhere", "/nowhere", 2000);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("without CUDA"), std::string::npos) << e.what();
  }
}

TEST(DenseStereo, RunsUndistortionStereoAndFusionThenReadsTheCloud) {
  testkit::TempDir tmp;
  TriangleMesh cloud;
  for (int i = 0; i < 10; ++i) {
    cloud.vertices.emplace_back(i, 2.0 * i, -i);
    cloud.normals.emplace_back(0, 0, 1);
    cloud.colors.push_back({10, 20, 30});
  }
  WritePly(tmp / "cloud.ply", cloud, PlyFormat::kBinaryFloatPoints);
  // Records each command with its arguments; stereo_fusion "fuses" the prepared cloud.
  const fs::path fake = tmp / "colmap";
  std::ofstream(fake) << "#!/bin/sh\n"
                         "echo \"$@\" >> " << (tmp / "calls.txt").string() << "\n"
                         "if [ \"$1\" = stereo_fusion ]; then\n"
                         "  while [ $# -gt 0 ]; do [ \"$1\" = --output_path ] && cp "
                      << (tmp / "cloud.ply").string() << " \"$2\"; shift; done\n"
                         "fi\n";
  fs::permissions(fake, fs::perms::owner_all);
  ColmapInstallation colmap;
  colmap.executable = fake;
  colmap.version = "3.8";
  colmap.cuda = true;
  const TriangleMesh fused = DenseStereoPoints(colmap, tmp / "sparse", tmp / "photos", tmp / "ws", 1600);
  ASSERT_EQ(fused.vertices.size(), 10u);
  EXPECT_DOUBLE_EQ(fused.vertices[3].y(), 6.0);
  ASSERT_EQ(fused.normals.size(), 10u);

  std::ifstream calls(tmp / "calls.txt");
  std::vector<std::string> lines;
  for (std::string line; std::getline(calls, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("image_undistorter", 0), 0u);
  EXPECT_NE(lines[0].find("--max_image_size 1600"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find((tmp / "ws/dense").string()), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].rfind("patch_match_stereo", 0), 0u);
  EXPECT_NE(lines[1].find("--PatchMatchStereo.geom_consistency 1"), std::string::npos);
  EXPECT_EQ(lines[2].rfind("stereo_fusion", 0), 0u);
  EXPECT_NE(lines[2].find("--input_type geometric"), std::string::npos);
  EXPECT_TRUE(fs::exists(tmp / "ws/patch_match_stereo.log"));
}

}  // namespace
}  // namespace ulr
