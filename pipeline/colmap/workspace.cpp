#include "pipeline/colmap/workspace.h"

#include <algorithm>
#include <system_error>
#include <thread>

#include "io/core/error.h"

namespace ulr {
namespace fs = std::filesystem;

fs::path WorkspacePath(const fs::path& output, const fs::path& requested) {
  return requested.empty() ? fs::path(fs::absolute(output).lexically_normal().string() + ".workspace") : requested;
}

fs::path PrepareWorkspace(const fs::path& output, const fs::path& requested) {
  const fs::path workspace = WorkspacePath(output, requested);
  std::error_code ec;
  fs::create_directories(workspace, ec);
  if (ec || !fs::is_directory(workspace)) ThrowIn(workspace, StrCat("cannot create the workspace: ", ec.message()));
  return workspace;
}

int WorkerThreads(int requested) {
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace ulr
