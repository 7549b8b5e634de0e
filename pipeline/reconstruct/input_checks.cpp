#include "pipeline/reconstruct/input_checks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <system_error>

#include "io/bundle/bundle.h"
#include "io/core/atomic_directory.h"
#include "io/core/error.h"
#include "io/core/paths.h"
#include "io/image/mask.h"
#include "io/ply/ply.h"
#include "pipeline/colmap/feature_budget.h"
#include "pipeline/colmap/workspace.h"
#include "pipeline/progress.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// An object photographed whole leaves most of the frame's border background.
constexpr double kInvertedBorderFraction = 0.5;
// COLMAP's database: 128 descriptor bytes and 24 keypoint bytes per feature, about as
// much again in matches.
constexpr double kDatabaseBytesPerFeature = 2 * (128 + 24);

// The nearest existing folder at or above `path` (the one whose file system it will use).
fs::path ExistingAncestor(fs::path path) {
  path = fs::absolute(path).lexically_normal();
  while (!path.empty() && !fs::exists(path) && path.has_parent_path() && path.parent_path() != path) {
    path = path.parent_path();
  }
  return path;
}

std::string Gib(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

// Problems with where things are: an output or workspace inside an input would be seen
// as input (or replaced with it); an input inside them could be deleted.
void CheckPlaces(const ReconstructOptions& options, const fs::path& workspace, std::vector<std::string>& problems) {
  for (std::string& p : PlacementProblems({{"the output", options.output}, {"the workspace", workspace}},
                                          {{"the photo folder", options.photos}, {"the mask folder", options.masks},
                                           {"--mesh", options.mesh}})) {
    problems.push_back(std::move(p));
  }
  try {
    AtomicDirectory probe(options.output, {options.force, {kBundleFileName}});
  } catch (const Error& e) {
    problems.push_back(e.what());
  }
}

void CheckMesh(const fs::path& mesh, std::vector<std::string>& problems) {
  if (mesh.empty()) return;
  try {
    if (ReadPly(mesh).faces.empty()) problems.push_back(StrCat(mesh.string(), ": --mesh has no faces"));
  } catch (const Error& e) {
    problems.push_back(StrCat("--mesh: ", e.what()));
  }
}

// A mask this full of object carves nothing: a white image, or a threshold gone wrong.
constexpr double kFullMaskFraction = 0.99;

// Every usable photo's mask: found, decodes, the photo's size; warnings for masks that
// look inverted, empty or full, and for a set where most are empty or full. Returns the
// naming summary.
std::string CheckMasks(const ReconstructOptions& options, const PhotoSurvey& survey,
                       std::vector<std::string>& problems, std::vector<std::string>& warnings) {
  std::map<MaskNaming, int> namings;
  std::vector<std::string> inverted, empty, full;
  size_t checked = 0;
  Progress progress("checking masks", survey.photos.size());
  for (const CameraGroup& group : survey.groups) {
    for (const std::string& name : group.photos) {
      progress.Advance();
      const std::optional<FoundMask> found = FindMask(options.masks, name, options.photos / name);
      if (!found) {
        problems.push_back(StrCat(options.masks.string(), ": no mask for ", name, " (looked for ",
                                  MaskNamingsTried(name), ")"));
        continue;
      }
      ++namings[found->naming];
      try {
        const Image mask = ReadMask(found->file);
        if (mask.width != group.width || mask.height != group.height) {
          problems.push_back(StrCat(found->file.string(), ": mask is ", mask.width, "x", mask.height, ", its photo ",
                                    name, " ", group.width, "x", group.height));
          continue;
        }
        if (BorderObjectFraction(mask) > kInvertedBorderFraction) inverted.push_back(found->file.filename().string());
        const double object = ObjectFraction(mask);
        if (object == 0.0) empty.push_back(found->file.filename().string());
        if (object >= kFullMaskFraction) full.push_back(found->file.filename().string());
        ++checked;
      } catch (const Error& e) {
        problems.push_back(e.what());
      }
    }
  }
  if (!inverted.empty()) {
    warnings.push_back(StrCat(inverted.size(), " masks are mostly white at their border (", inverted.front(),
                              inverted.size() > 1 ? ", ..." : "", "): probably inverted; ulr reads white as "
                              "the object and black as background"));
  }
  if (!empty.empty()) {
    warnings.push_back(StrCat(empty.size(), " masks mark no object pixel (", empty.front(),
                              empty.size() > 1 ? ", ..." : "", "): those photos add nothing to the proxy"));
  }
  if (!full.empty()) {
    warnings.push_back(StrCat(full.size(), " masks mark (almost) every pixel as object (", full.front(),
                              full.size() > 1 ? ", ..." : "", "): those photos carve nothing from the proxy"));
  }
  if (checked > 0 && 2 * (empty.size() + full.size()) > checked) {
    warnings.push_back(StrCat(empty.size() + full.size(), " of ", checked,
                              " masks cover nothing or everything: the proxy will rest on the few others and "
                              "the sparse points; is --masks the right folder, in the right convention?"));
  }
  std::string summary;
  for (const auto& [naming, count] : namings) {
    summary += StrCat(summary.empty() ? "" : "; ", count, " named ", DescribeMaskNaming(naming));
  }
  return summary + (summary.empty() ? "" : ", thresholded at 50%");
}

void CheckDiskSpace(const ReconstructOptions& options, const PhotoSurvey& survey, const fs::path& workspace,
                    std::vector<std::string>& problems) {
  int longest = 1;
  for (const CameraGroup& g : survey.groups) longest = std::max({longest, g.width, g.height});
  const DiskNeed need = EstimateDiskNeed(survey, FeatureBudgetFor(longest, options.working_size).max_features,
                                         options.max_size);
  const fs::path workspace_root = ExistingAncestor(workspace);
  const fs::path output_root = ExistingAncestor(options.output);
  std::error_code a, b;
  const fs::space_info workspace_space = fs::space(workspace_root, a);
  const fs::space_info output_space = fs::space(output_root, b);
  if (a || b) return;  // cannot tell: the writes themselves still fail cleanly
  // One file system for both (the usual case) must hold both.
  const bool shared = workspace_space.capacity == output_space.capacity &&
                      workspace_space.available == output_space.available;
  const auto check = [&](const fs::path& where, uint64_t available, uint64_t needed, const char* what) {
    if (available < needed) {
      problems.push_back(StrCat(where.string(), ": ", Gib(static_cast<double>(available)), " free, ", what,
                                " needs about ", Gib(static_cast<double>(needed)), "; free some space or pass "
                                "--workspace/an output on a larger disk"));
    }
  };
  if (shared) {
    check(output_root, output_space.available, need.workspace_bytes + need.bundle_bytes, "the workspace and bundle");
  } else {
    check(workspace_root, workspace_space.available, need.workspace_bytes, "the workspace");
    check(output_root, output_space.available, need.bundle_bytes, "the bundle");
  }
}

}  // namespace

DiskNeed EstimateDiskNeed(const PhotoSurvey& survey, int max_features, int bundle_max_size) {
  DiskNeed need;
  for (const CameraGroup& g : survey.groups) {
    double pixels = static_cast<double>(g.width) * g.height;
    const int longest = std::max(g.width, g.height);
    if (bundle_max_size > 0 && longest > bundle_max_size) pixels *= std::pow(bundle_max_size / double(longest), 2);
    const double photos = static_cast<double>(g.photos.size());
    need.workspace_bytes += static_cast<uint64_t>(photos * max_features * kDatabaseBytesPerFeature);
    need.bundle_bytes += static_cast<uint64_t>(photos * pixels * 3 * 0.5);
  }
  return need;
}

CheckedInputs CheckReconstructInputs(const ReconstructOptions& options) {
  options.Check();  // option values: one clear error each, before anything is read
  std::vector<std::string> problems;
  const fs::path workspace = WorkspacePath(options.output, options.workspace);
  CheckPlaces(options, workspace, problems);
  CheckMesh(options.mesh, problems);

  // Masks kept beside the photos are not photos.
  std::set<std::string> mask_files;
  if (!options.masks.empty() && IsInsideFolder(options.masks, options.photos) &&
      IsInsideFolder(options.photos, options.masks)) {
    for (const fs::path& file : PhotoFilesIn(options.photos)) {
      if (auto mask = FindMask(options.masks, file.filename().string(), file)) {
        mask_files.insert(mask->file.filename().string());
      }
    }
  }
  CheckedInputs checked;
  bool any_photo = true;
  try {
    checked.survey = SurveyPhotos(options.photos, /*skip_unreadable=*/true, mask_files);
  } catch (const Error& e) {
    any_photo = false;
    problems.push_back(e.what());  // no photo at all; the other checks still run
  }
  PhotoSurvey& survey = checked.survey;
  if (!options.skip_bad_photos) {
    // Each entry is "NAME: PATH: why".
    for (const std::string& u : survey.unreadable) {
      problems.push_back(u.substr(u.find(": ") + 2) + "; replace it, move it out, or pass --skip-bad-photos");
    }
    survey.unreadable.clear();
  }
  if (any_photo && survey.photos.size() < 3) {
    problems.push_back(StrCat(options.photos.string(), ": found ", survey.photos.size(),
                              " usable photos; a reconstruction needs at least 3 overlapping ones"));
  }
  checked.warnings = SurveyWarnings(survey);
  if (!options.masks.empty()) checked.masks = CheckMasks(options, survey, problems, checked.warnings);
  CheckDiskSpace(options, survey, workspace, problems);

  if (!problems.empty()) {
    std::string list;
    for (const std::string& p : problems) list += "\n  " + p;
    throw Error(StrCat("reconstruct: ", problems.size(), problems.size() == 1 ? " problem" : " problems",
                       " with the inputs (nothing was run):", list));
  }
  return checked;
}

}  // namespace ulr
