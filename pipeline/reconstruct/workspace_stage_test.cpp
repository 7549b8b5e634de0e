#include "pipeline/reconstruct/workspace_stage.h"

#include <gtest/gtest.h>

#include <fstream>

#include "pipeline/progress.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

using testkit::TempDir;

// Runs a chain of three stages with these inputs; returns which were already done.
std::vector<bool> RunChain(const std::filesystem::path& workspace, const std::vector<std::string>& inputs) {
  std::vector<StageTime> times;
  WorkspaceStage a(workspace, "a", inputs[0], nullptr, times);
  WorkspaceStage b(workspace, "b", inputs[1], &a, times);
  WorkspaceStage c(workspace, "c", inputs[2], &b, times);
  const std::vector<bool> done = {a.Done(), b.Done(), c.Done()};
  a.Finish(done[0]);
  b.Finish(done[1]);
  c.Finish(done[2]);
  return done;
}

TEST(WorkspaceStage, ReusesOnlyWhatItsInputsAndUpstreamAllow) {
  Progress::SetQuiet(true);
  TempDir workspace;
  EXPECT_EQ(RunChain(workspace.path(), {"x", "y", "z"}), (std::vector<bool>{false, false, false}));
  EXPECT_EQ(RunChain(workspace.path(), {"x", "y", "z"}), (std::vector<bool>{true, true, true}));
  // A change in the middle reruns that stage and everything after it, never before it.
  EXPECT_EQ(RunChain(workspace.path(), {"x", "y2", "z"}), (std::vector<bool>{true, false, false}));
  EXPECT_EQ(RunChain(workspace.path(), {"x", "y2", "z"}), (std::vector<bool>{true, true, true}));
  // A change at the start reaches the last stage through the keys alone.
  EXPECT_EQ(RunChain(workspace.path(), {"x2", "y2", "z"}), (std::vector<bool>{false, false, false}));
}

TEST(WorkspaceStage, KeysSeparateWhereInputsSplitAndADamagedStampReruns) {
  Progress::SetQuiet(true);
  TempDir workspace;
  std::vector<StageTime> times;
  // The same text split differently between a stage and its upstream is another key.
  const WorkspaceStage a1(workspace.path(), "a", "ab", nullptr, times);
  const WorkspaceStage a2(workspace.path(), "a", "a", nullptr, times);
  const WorkspaceStage b1(workspace.path(), "b", "c", &a1, times);
  const WorkspaceStage b2(workspace.path(), "b", "bc", &a2, times);
  EXPECT_NE(b1.key(), b2.key());
  EXPECT_EQ(b1.key().size(), 16u);

  WorkspaceStage stage(workspace.path(), "features", "inputs", nullptr, times);
  stage.Finish(false);
  EXPECT_TRUE(stage.Done());
  std::ofstream(workspace / "features.done") << "0000";  // a stamp cut short
  EXPECT_FALSE(stage.Done());
  ASSERT_EQ(times.size(), 1u);
  EXPECT_EQ(times[0].stage, "features");
  EXPECT_FALSE(times[0].reused);
}

TEST(WorkspaceStage, AMovedWorkspaceIsReused) {
  Progress::SetQuiet(true);
  TempDir tmp;
  const std::filesystem::path first = tmp / "first.workspace", second = tmp / "moved" / "second.workspace";
  std::filesystem::create_directories(first);
  const auto database_args = [](const std::filesystem::path& workspace, const std::string& photos) {
    return "--database_path " + (workspace / "database.db").string() + " --image_path " + photos;
  };
  std::vector<StageTime> times;
  WorkspaceStage(first, "features", database_args(first, "/photos"), nullptr, times).Finish(false);
  std::filesystem::create_directories(second.parent_path());
  std::filesystem::rename(first, second);
  EXPECT_TRUE(WorkspaceStage(second, "features", database_args(second, "/photos"), nullptr, times).Done());
  // Other paths still count: the photos are another input.
  EXPECT_FALSE(WorkspaceStage(second, "features", database_args(second, "/other"), nullptr, times).Done());
  // A workspace named inside the inputs without a separator after it is text, not a path.
  WorkspaceStage(second, "notes", second.string(), nullptr, times).Finish(false);
  EXPECT_FALSE(WorkspaceStage(second, "notes", (tmp / "elsewhere").string(), nullptr, times).Done());
}

}  // namespace
}  // namespace ulr
