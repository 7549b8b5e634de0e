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

struct AgisoftChunk {
  int id = 0;
  std::string label;
  std::vector<AgisoftSensor> sensors;
  std::vector<AgisoftCamera> cameras;
  std::map<int, Similarity3> components;    // world_from_component, only those with a transform
  std::optional<Similarity3> world_from_chunk;  // x_world = S(x_chunk)
  std::map<std::string, std::string> frame_paths;  // nested layout: "frame.zip" path per frame id
  std::string tie_points_path;    // flat layout: points0.ply (chunk coordinates)
  std::map<int, std::string> projections_paths;    // flat layout: camera id -> projectionsN.ply

  const AgisoftSensor* FindSensor(int id) const;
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

// A nested layout's frame.zip doc.xml (<frame><cameras><camera camera_id><photo path>):
// photo paths by camera id, as stored (relative to the frame.zip's folder).
std::map<int, std::string> ParseAgisoftFramePhotos(const std::string& xml, const std::string& source);

// A .psx stub (<document path="{projectname}.files/project.zip"/>): the path, with
// {projectname} replaced by `project_name`.
std::string ParsePsxStub(const std::string& xml, const std::string& source, const std::string& project_name);

// Agisoft's tie point tables (binary little-endian PLY): points (x, y, z, id) in chunk
// coordinates and projections (x, y, size, id) per camera.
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

}  // namespace ulr
