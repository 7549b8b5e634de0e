// Agisoft projects as they lie on disk: a PhotoScan .psz (a zip with a flat doc.xml, or
// holding a tree of nested zips), a Metashape .psx with its NAME.files/ tree
// (project.zip -> N/chunk.zip -> N/0/frame.zip), or a cameras.xml export. Archive
// members are read through ZipArchive's path and size guards; a member path that would
// leave its archive or project is refused.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/agisoft/agisoft_project.h"
#include "io/geometry/mesh.h"

namespace ulr {

struct AgisoftMaskImage {
  std::string member;  // its name in the archive ("c3.png"): the extension says the format
  std::string bytes;
};

// A project's chunk with everything needed to find its photos, and what its frame holds:
// tie points, the built mesh, masks. Each product is read where the project has it
// (inline in a flat .psz, or point_cloud.zip / model.zip / masks.zip in a nested tree);
// one the project names but lacks (a copied project) is left out with a note.
struct AgisoftProject {
  AgisoftChunk chunk;
  std::string layout;                        // "psz (flat)", "psx (nested)", "cameras.xml", ...
  std::vector<std::filesystem::path> photo_bases;  // per camera index: the folder its stored path is relative to
  std::vector<AgisoftTiePoint> tie_points;   // chunk coordinates
  std::map<int, std::vector<AgisoftProjection>> projections;  // camera id -> tie point observations
  std::string tie_points_source;             // where they were read ("scan.files/0/0/point_cloud/point_cloud.zip")
  std::optional<TriangleMesh> model;         // the project's mesh, chunk coordinates (geometry only)
  std::string model_source;                  // "scan.files/0/0/model.1/model.zip:mesh.ply"
  std::map<int, AgisoftMaskImage> masks;     // camera id -> its mask (white = object)
  std::string masks_source;
  std::vector<std::string> notes;            // what the project names but lacks, or which model was chosen
};

// Reads the project's chosen chunk (`chunk_id`, -1: active). Throws ulr::Error naming the
// file for anything that is not an Agisoft project or breaks its rules.
AgisoftProject LoadAgisoftProject(const std::filesystem::path& project, int chunk_id);

// The file name of a path stored on any system ("C:\\x\\a.jpg", "//host/a.jpg").
std::string AgisoftStoredFileName(const std::string& stored);

}  // namespace ulr
