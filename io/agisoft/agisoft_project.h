// Agisoft PhotoScan / Metashape projects: the XML of a chunk (sensors, cameras,
// components, transforms, photo paths) in both calibration dialects, read into plain
// structs. The facts, established on real PhotoScan 1.2 and Metashape 1.7 projects:
//   - <camera><transform> maps camera -> chunk-internal coordinates (x right, y down,
//     z forward); absent means the camera is not aligned;
//   - chunk-internal -> world is x_w = s R x_i + t (the component's transform when the
//     camera has one, else the chunk's, else the identity);
//   - calibration dialect by tag: <f> (centre-relative cx, cy; b1, b2; p in Agisoft's
//     order) or <fx>/<fy> (absolute cx, cy; skew; p in OpenCV's order); the
//     "adjusted" calibration wins over "initial".
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/agisoft/agisoft_camera.h"
#include "io/geometry/rigid3.h"
#include "io/geometry/similarity3.h"

namespace ulr {

struct AgisoftSensor {
  int id = 0;
  std::string label;
  std::string type = "frame";     // only "frame" is supported for import
  AgisoftCalibration calibration;
  bool has_calibration = false;
  bool adjusted = false;          // the adjusted calibration (else initial)
  bool legacy_dialect = false;    // written as <fx>/<fy>
};

struct AgisoftCamera {
  int id = 0;
  std::string label;
  int sensor_id = 0;
  int component_id = -1;          // -1: none
  bool enabled = true;
  std::optional<Rigid3> chunk_from_camera;  // absent: not aligned
  std::string photo_path;         // as stored (frame <photo path>), may be empty
  int orientation = 1;            // EXIF-style orientation code
};

// A frame's tie point tables (binary PLY), named as stored: members of the document or
// archive that lists them. PhotoScan's flat .psz: points0.ply, tracks0.ply,
// projectionsN.ply; a nested point_cloud.zip: points.ply, tracks.ply, pK.ply.
struct AgisoftTiePointTables {
  std::string points;                      // x y z id: one row per point, chunk coordinates
  std::string tracks;                      // one row per track (its colour): the ids' range
  std::map<int, std::string> projections;  // camera id -> x y size id: one row per keypoint
};

// What a frame refers to besides its photos, paths as stored: relative to the frame
// archive's folder (nested layout) or members of the .psz (flat layout). Any of them may
// be missing from a copied project although the frame still names it.
struct AgisoftFrameProducts {
  std::string point_cloud;             // an archive of tie point tables (point_cloud.zip)
  std::string masks;                   // an archive of masks (masks.zip)
  std::map<int, std::string> models;   // model id (-1: none given) -> model.zip, or the mesh itself (.ply)
};

struct AgisoftFrame {
  std::map<int, std::string> photos;   // camera id -> stored photo path
  AgisoftTiePointTables tie_points;    // listed inline (flat layout)
  AgisoftFrameProducts products;
};

struct AgisoftChunk {
  int id = 0;
  std::string label;
  std::vector<AgisoftSensor> sensors;
  std::vector<AgisoftCamera> cameras;
  std::map<int, Similarity3> components;    // world_from_component, only those with a transform
  std::optional<Similarity3> world_from_chunk;  // x_world = S(x_chunk)
  std::map<std::string, std::string> frame_paths;  // nested layout: "frame.zip" path per frame id
  AgisoftFrame frame;             // flat layout: the first frame, inline (photos also set on the cameras)
  int active_model_id = -1;       // <models active_id>: which of a frame's models is current

  const AgisoftSensor* FindSensor(int id) const;
  const AgisoftCamera* FindCamera(int id) const;  // nullptr: the chunk has no such camera
  // The transform for a camera's world coordinates (component, else chunk, else none).
  Similarity3 WorldFromChunkFor(const AgisoftCamera& camera) const;
};

// A chunk element (<chunk> inside doc.xml, the root of a nested chunk.zip's doc.xml, or
// the <chunk> of a cameras.xml export). `source` names the file in errors.
AgisoftChunk ParseAgisoftChunk(const std::string& xml, const std::string& source);

struct AgisoftDocument {
  std::string version;
  int active_chunk_id = -1;
  std::vector<AgisoftChunk> chunks;                // inline chunks (flat layout)
  std::map<int, std::string> chunk_paths;          // nested layout: chunk id -> "0/chunk.zip"
};

// A doc.xml of a .psz or project.zip: <document> with <chunks>, the chunks inline or
// referenced by path; or a cameras.xml export (<document> with one <chunk>). Throws
// ulr::Error naming `source` for malformed XML or missing required fields.
AgisoftDocument ParseAgisoftDocument(const std::string& xml, const std::string& source);

// A nested layout's frame.zip doc.xml (<frame><cameras><camera camera_id><photo path>,
// <point_cloud path>, <masks path>, <model id path>): paths as stored (relative to the
// frame.zip's folder).
AgisoftFrame ParseAgisoftFrame(const std::string& xml, const std::string& source);

// The doc.xml of the archives a frame refers to: point_cloud.zip (<point_cloud> with
// <points path>, <tracks path>, <projections camera_id path>), masks.zip (<masks> with
// <mask camera_id path>: camera id -> member) and model.zip (<model><mesh path>: the
// mesh's member). Throw ulr::Error naming `source` when the root or a path is missing.
AgisoftTiePointTables ParseAgisoftPointCloudIndex(const std::string& xml, const std::string& source);
std::map<int, std::string> ParseAgisoftMaskIndex(const std::string& xml, const std::string& source);
std::string ParseAgisoftModelIndex(const std::string& xml, const std::string& source);

// A .psx stub (<document path="{projectname}.files/project.zip"/>): the path, with
// {projectname} replaced by `project_name`.
std::string ParsePsxStub(const std::string& xml, const std::string& source, const std::string& project_name);

// Agisoft's tie point tables (binary little-endian PLY): points (x, y, z, id) in chunk
// coordinates, projections (x, y, size, id) per camera, and the number of tracks (rows of
// the tracks table), which bounds every id. Ids that are negative or not whole, and
// coordinates that are not finite, are errors naming `source`.
struct AgisoftTiePoint {
  Eigen::Vector3d xyz;  // chunk-internal
  int64_t id = 0;
};
struct AgisoftProjection {
  Eigen::Vector2d xy;  // pixels
  int64_t id = 0;      // tie point id
};
std::vector<AgisoftTiePoint> ParseAgisoftPoints(const std::string& ply, const std::string& source);
std::vector<AgisoftProjection> ParseAgisoftProjections(const std::string& ply, const std::string& source);
size_t CountAgisoftTracks(const std::string& ply, const std::string& source);

}  // namespace ulr
