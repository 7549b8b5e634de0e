// Agisoft projects as they lie on disk: a PhotoScan .psz (a zip with a flat doc.xml, or
// holding a tree of nested zips), a Metashape .psx with its NAME.files/ tree
// (project.zip -> N/chunk.zip -> N/0/frame.zip), or a cameras.xml export. Archive
// members are read through ZipArchive's path and size guards; a member path that would
// leave its archive or project is refused.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/agisoft/agisoft_project.h"

namespace ulr {

// A project's chunk with everything needed to find its photos and tie points.
struct AgisoftProject {
  AgisoftChunk chunk;
  std::string layout;                        // "psz (flat)", "psx (nested)", "cameras.xml", ...
  std::vector<std::filesystem::path> photo_bases;  // per camera index: the folder its stored path is relative to
  std::vector<AgisoftTiePoint> tie_points;   // chunk coordinates (flat layout only)
  std::map<int, std::vector<AgisoftProjection>> projections;  // camera id -> tie point observations
};

// Reads the project's chosen chunk (`chunk_id`, -1: active). Throws ulr::Error naming the
// file for anything that is not an Agisoft project or breaks its rules.
AgisoftProject LoadAgisoftProject(const std::filesystem::path& project, int chunk_id);

// The file name of a path stored on any system ("C:\\x\\a.jpg", "//host/a.jpg").
std::string AgisoftStoredFileName(const std::string& stored);

}  // namespace ulr
