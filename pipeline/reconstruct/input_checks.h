// Everything `ulr reconstruct` will need, checked in the first seconds, before COLMAP
// runs: a problem found after an hour of matching is an hour lost. Every problem is
// collected and reported at once, each with its file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/reconstruct/photo_survey.h"
#include "pipeline/reconstruct/reconstruct.h"

namespace ulr {

struct CheckedInputs {
  PhotoSurvey survey;                 // the usable photos and their cameras
  // Which mask naming was found (and how many masks each), e.g. "66 masks named
  // NAME.png (COLMAP's layout, e.g. IMG_1.JPG.png)"; empty without --masks.
  std::string masks;
  std::vector<std::string> warnings;  // for stderr: survey findings, masks that look inverted
};

// Checks the options, the photos (decode, at least 3), each photo's mask (found, the
// photo's size, decodes, not mostly object at its border), --mesh (reads, has faces),
// that neither the workspace nor the output lies inside an input or an input inside
// them, that the output may be written (exists only with --force), and that the file
// systems of the workspace and output have room. Throws one ulr::Error listing every
// problem found.
CheckedInputs CheckReconstructInputs(const ReconstructOptions& options);

// Room a run plausibly needs: COLMAP's database (features of every photo) in the
// workspace, and the undistorted photos in the bundle (as PNG, about half their raw
// size). A lower estimate: refusing a run that would have fit is worse than a late error.
struct DiskNeed {
  uint64_t workspace_bytes = 0;
  uint64_t bundle_bytes = 0;
};
DiskNeed EstimateDiskNeed(const PhotoSurvey& survey, int max_features, int bundle_max_size);

}  // namespace ulr
