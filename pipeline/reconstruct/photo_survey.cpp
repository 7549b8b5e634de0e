#include "pipeline/reconstruct/photo_survey.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/hash.h"
#include "io/image/image.h"
#include "pipeline/colmap/matching_plan.h"
#include "pipeline/progress.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

std::string GroupLabel(const PhotoMetadata& m) {
  std::string body = m.make.empty() && m.model.empty() ? "" : m.make + (m.make.empty() ? "" : " ") + m.model;
  std::string label = body.empty() ? "" : body + ", ";
  if (m.focal_length_mm > 0) label += StrCat(std::round(m.focal_length_mm * 10) / 10, " mm, ");
  label += StrCat(m.width, "x", m.height);
  if (body.empty() && m.focal_length_mm <= 0) label += ", no EXIF";
  return label;
}

}  // namespace

std::vector<fs::path> PhotoFilesIn(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && HasPhotoExtension(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

PhotoSurvey SurveyPhotos(const fs::path& folder, bool skip_unreadable, const std::set<std::string>& not_photos) {
  if (!fs::is_directory(folder)) ThrowIn(folder, "not a folder of photos");
  std::vector<fs::path> candidates;
  PhotoSurvey survey;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    if (not_photos.count(entry.path().filename().string())) continue;
    if (HasPhotoExtension(entry.path())) candidates.push_back(entry.path());
    else ++survey.other_files;
  }
  std::sort(candidates.begin(), candidates.end());
  if (candidates.empty()) {
    ThrowIn(folder, StrCat("no photos here (looked for .jpg, .jpeg, .png, .tif, .tiff, .bmp; ",
                           survey.other_files, " other files)"));
  }

  std::map<std::string, CameraGroup> groups;  // by label: ordered, so reproducible
  std::map<std::string, std::string> times;   // photo -> EXIF capture time
  std::map<uint64_t, std::vector<std::pair<std::string, fs::path>>> seen;
  std::vector<std::string> failures;
  Progress progress("checking photos", candidates.size());
  for (const fs::path& file : candidates) {
    const std::string name = file.filename().string();
    progress.Advance();
    try {
      CheckImageDecodes(file);
      const PhotoMetadata m = ReadPhotoMetadata(file);
      const std::string bytes = ReadWholeFile(file);
      // Equal fingerprints are confirmed byte by byte.
      auto& same_print = seen[Fnv1a64(bytes)];
      const auto copy = std::find_if(same_print.begin(), same_print.end(),
                                     [&](const auto& s) { return ReadWholeFile(s.second) == bytes; });
      if (copy != same_print.end()) {
        survey.duplicates.emplace_back(name, copy->first);
        continue;
      }
      same_print.emplace_back(name, file);
      if (m.orientation != 1) survey.rotated.push_back(name);
      CameraGroup& group = groups[GroupLabel(m)];
      if (group.photos.empty()) {
        group.label = GroupLabel(m);
        group.width = m.width;
        group.height = m.height;
        group.focal_length_px = m.focal_length_px;
      }
      group.photos.push_back(name);
      survey.photos.push_back(name);
      times[name] = m.capture_time;
    } catch (const Error& e) {
      failures.push_back(e.what());
      survey.unreadable.push_back(StrCat(name, ": ", e.what()));
    }
  }
  if (!failures.empty() && !skip_unreadable) {
    std::string list;
    for (size_t i = 0; i < failures.size() && i < 5; ++i) list += "\n  " + failures[i];
    if (failures.size() > 5) list += StrCat("\n  ... and ", failures.size() - 5, " more");
    ThrowIn(folder, StrCat(failures.size(), " of ", candidates.size(), " photos do not decode:", list,
                           "\nreplace them, move them out of the folder, or pass --skip-bad-photos"));
  }
  for (auto& [label, group] : groups) survey.groups.push_back(std::move(group));
  survey.capture_order = survey.photos;
  const bool timed = !times.empty() && std::all_of(times.begin(), times.end(), [](const auto& t) {
    return !t.second.empty();
  });
  std::sort(survey.capture_order.begin(), survey.capture_order.end(), [&](const std::string& a, const std::string& b) {
    if (timed && times[a] != times[b]) return times[a] < times[b];
    return NaturalLess(a, b);
  });
  survey.capture_order_source = timed ? "EXIF capture time" : "file names";
  return survey;
}

std::vector<std::string> SurveyWarnings(const PhotoSurvey& s) {
  std::vector<std::string> w;
  for (const std::string& u : s.unreadable) w.push_back("skipped (does not decode): " + u);
  for (const auto& [copy, original] : s.duplicates) {
    w.push_back(StrCat("skipped ", copy, ": a byte-identical copy of ", original));
  }
  if (!s.rotated.empty()) {
    // COLMAP reads pixels as stored; the bundle keeps them so too, with matching cameras.
    w.push_back(StrCat(s.rotated.size(), " photos carry an EXIF rotation (", s.rotated.front(),
                       s.rotated.size() > 1 ? ", ..." : "", "); they are used as stored, which COLMAP and "
                       "the bundle agree on"));
  }
  if (s.groups.size() > 1) {
    std::string labels;
    for (const CameraGroup& g : s.groups) labels += StrCat("\n  ", g.photos.size(), " x ", g.label);
    w.push_back(StrCat(s.groups.size(), " cameras (body, focal length or size differ), each with its own "
                       "intrinsics:", labels));
  }
  return w;
}

}  // namespace ulr
