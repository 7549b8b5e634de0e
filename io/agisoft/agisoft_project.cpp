#include "io/agisoft/agisoft_project.h"

#include <pugixml.hpp>

#include <cmath>
#include <cstring>
#include <sstream>

#include "io/core/error.h"

namespace ulr {
namespace {

std::vector<double> Numbers(const pugi::xml_node& node) {
  std::vector<double> values;
  std::stringstream in(node.text().as_string());
  for (double v; in >> v;) values.push_back(v);
  return values;
}

double Number(const pugi::xml_node& parent, const char* name) {
  const pugi::xml_node child = parent.child(name);
  return child ? child.text().as_double(0.0) : 0.0;
}

Similarity3 ParseSimilarity(const pugi::xml_node& transform, const std::string& source) {
  Similarity3 s;
  if (const pugi::xml_node r = transform.child("rotation")) {
    const std::vector<double> v = Numbers(r);
    if (v.size() != 9) throw Error(StrCat(source, ": <transform><rotation> needs 9 numbers, has ", v.size()));
    for (int i = 0; i < 9; ++i) s.rotation(i / 3, i % 3) = v[static_cast<size_t>(i)];
  }
  if (const pugi::xml_node t = transform.child("translation")) {
    const std::vector<double> v = Numbers(t);
    if (v.size() != 3) throw Error(StrCat(source, ": <transform><translation> needs 3 numbers, has ", v.size()));
    s.translation = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (const pugi::xml_node sc = transform.child("scale")) s.scale = sc.text().as_double(1.0);
  if (!(s.scale > 0) || !s.rotation.allFinite() || !s.translation.allFinite()) {
    throw Error(StrCat(source, ": <transform> is not a valid similarity"));
  }
  return s;
}

// The adjusted calibration if there is one, else the initial one; either dialect.
void ParseCalibration(const pugi::xml_node& sensor, AgisoftSensor& out, const std::string& source) {
  pugi::xml_node chosen;
  for (const pugi::xml_node c : sensor.children("calibration")) {
    if (!chosen || std::strcmp(c.attribute("class").as_string(), "adjusted") == 0) chosen = c;
  }
  if (!chosen) return;
  out.has_calibration = true;
  out.adjusted = std::strcmp(chosen.attribute("class").as_string(), "adjusted") == 0;
  pugi::xml_node resolution = chosen.child("resolution");
  if (!resolution) resolution = sensor.child("resolution");
  const int width = resolution.attribute("width").as_int(0), height = resolution.attribute("height").as_int(0);
  if (width <= 0 || height <= 0) {
    throw Error(StrCat(source, ": sensor ", out.id, " has no <resolution width height>"));
  }
  if (chosen.child("fx")) {
    out.legacy_dialect = true;
    LegacyAgisoftCalibration l;
    l.width = width;
    l.height = height;
    l.fx = Number(chosen, "fx");
    l.fy = chosen.child("fy") ? Number(chosen, "fy") : l.fx;
    l.cx = Number(chosen, "cx");
    l.cy = Number(chosen, "cy");
    l.skew = Number(chosen, "skew");
    l.k1 = Number(chosen, "k1");
    l.k2 = Number(chosen, "k2");
    l.k3 = Number(chosen, "k3");
    l.k4 = Number(chosen, "k4");
    l.p1 = Number(chosen, "p1");
    l.p2 = Number(chosen, "p2");
    out.calibration = FromLegacy(l);
  } else if (chosen.child("f")) {
    AgisoftCalibration& c = out.calibration;
    c.width = width;
    c.height = height;
    c.f = Number(chosen, "f");
    c.cx = Number(chosen, "cx");
    c.cy = Number(chosen, "cy");
    c.b1 = Number(chosen, "b1");
    c.b2 = Number(chosen, "b2");
    c.k1 = Number(chosen, "k1");
    c.k2 = Number(chosen, "k2");
    c.k3 = Number(chosen, "k3");
    c.k4 = Number(chosen, "k4");
    c.p1 = Number(chosen, "p1");
    c.p2 = Number(chosen, "p2");
    c.p3 = Number(chosen, "p3");
    c.p4 = Number(chosen, "p4");
  } else {
    throw Error(StrCat(source, ": sensor ", out.id, "'s <calibration> has neither <f> nor <fx>"));
  }
  const AgisoftCalibration& c = out.calibration;
  if (!(c.f > 0) || !(c.f + c.b1 > 0)) throw Error(StrCat(source, ": sensor ", out.id, " has a focal length <= 0"));
}

Rigid3 ParseCameraTransform(const pugi::xml_node& transform, const std::string& source, int camera_id) {
  const std::vector<double> v = Numbers(transform);
  if (v.size() != 16) {
    throw Error(StrCat(source, ": camera ", camera_id, "'s <transform> needs 16 numbers, has ", v.size()));
  }
  Rigid3 pose;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.rotation(r, c) = v[static_cast<size_t>(4 * r + c)];
    pose.translation(r) = v[static_cast<size_t>(4 * r + 3)];
  }
  const double orthogonality = (pose.rotation * pose.rotation.transpose() - Eigen::Matrix3d::Identity()).norm();
  if (!pose.rotation.allFinite() || !pose.translation.allFinite() || orthogonality > 1e-6 ||
      pose.rotation.determinant() < 0) {
    throw Error(StrCat(source, ": camera ", camera_id, "'s <transform> is not a rigid motion"));
  }
  return pose;
}

// <point_cloud> (inline in a flat frame, or the root of point_cloud.zip's doc.xml).
AgisoftTiePointTables TablesOf(const pugi::xml_node& cloud) {
  AgisoftTiePointTables tables;
  tables.points = cloud.child("points").attribute("path").as_string();
  tables.tracks = cloud.child("tracks").attribute("path").as_string();
  for (const pugi::xml_node p : cloud.children("projections")) {
    tables.projections[p.attribute("camera_id").as_int(-1)] = p.attribute("path").as_string();
  }
  return tables;
}

AgisoftFrame FrameOf(const pugi::xml_node& frame) {
  AgisoftFrame out;
  for (const pugi::xml_node c : frame.child("cameras").children("camera")) {
    out.photos[c.attribute("camera_id").as_int(-1)] = c.child("photo").attribute("path").as_string();
  }
  if (const pugi::xml_node cloud = frame.child("point_cloud")) {
    if (const pugi::xml_attribute path = cloud.attribute("path")) {
      out.products.point_cloud = path.as_string();
    } else {
      out.tie_points = TablesOf(cloud);
    }
  }
  out.products.masks = frame.child("masks").attribute("path").as_string();
  for (const pugi::xml_node model : frame.children("model")) {
    // <model id path="model.1/model.zip"/>, or (older) the mesh inline: <model><mesh path>.
    std::string path = model.attribute("path").as_string();
    if (path.empty()) path = model.child("mesh").attribute("path").as_string();
    if (!path.empty()) out.products.models[model.attribute("id").as_int(-1)] = path;
  }
  return out;
}

AgisoftChunk ParseChunkNode(const pugi::xml_node& chunk, const std::string& source) {
  AgisoftChunk out;
  out.id = chunk.attribute("id").as_int(0);
  out.label = chunk.attribute("label").as_string();
  for (const pugi::xml_node s : chunk.child("sensors").children("sensor")) {
    AgisoftSensor sensor;
    sensor.id = s.attribute("id").as_int(0);
    sensor.label = s.attribute("label").as_string();
    sensor.type = s.attribute("type").as_string("frame");
    ParseCalibration(s, sensor, source);
    out.sensors.push_back(sensor);
  }
  for (const pugi::xml_node c : chunk.child("components").children("component")) {
    if (const pugi::xml_node t = c.child("transform")) {
      out.components[c.attribute("id").as_int(0)] = ParseSimilarity(t, source);
    }
  }
  if (const pugi::xml_node t = chunk.child("transform")) out.world_from_chunk = ParseSimilarity(t, source);
  // Cameras may sit inside <group> elements.
  for (const pugi::xpath_node node : chunk.child("cameras").select_nodes(".//camera")) {
    const pugi::xml_node c = node.node();
    AgisoftCamera camera;
    camera.id = c.attribute("id").as_int(0);
    camera.label = c.attribute("label").as_string();
    camera.sensor_id = c.attribute("sensor_id").as_int(0);
    camera.component_id = c.attribute("component_id").as_int(-1);
    camera.enabled = c.attribute("enabled").as_bool(true);
    if (const pugi::xml_node t = c.child("transform")) camera.chunk_from_camera = ParseCameraTransform(t, source, camera.id);
    camera.orientation = c.child("orientation").text().as_int(1);
    out.cameras.push_back(camera);
  }
  out.active_model_id = chunk.child("models").attribute("active_id").as_int(-1);
  bool first_frame = true;
  for (const pugi::xml_node frame : chunk.child("frames").children("frame")) {
    if (const pugi::xml_attribute path = frame.attribute("path")) {
      out.frame_paths[frame.attribute("id").as_string("0")] = path.as_string();
      continue;
    }
    // A flat project's frame, inline. More than one is a 4D capture: the first is kept.
    if (!first_frame) continue;
    first_frame = false;
    out.frame = FrameOf(frame);
    for (AgisoftCamera& camera : out.cameras) {
      if (const auto photo = out.frame.photos.find(camera.id); photo != out.frame.photos.end()) {
        camera.photo_path = photo->second;
      }
    }
  }
  return out;
}

pugi::xml_document ParseXml(const std::string& xml, const std::string& source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result result = doc.load_buffer(xml.data(), xml.size());
  if (!result) {
    throw Error(StrCat(source, ": malformed XML at byte ", result.offset, ": ", result.description()));
  }
  return doc;
}

// Binary little-endian PLY with one vertex element of scalar properties: its layout,
// the row count checked against the bytes there are.
struct PlyProperty {
  std::string name;
  std::string type;
};
struct VertexLayout {
  size_t count = 0;
  size_t body = 0;       // offset of the first row
  size_t row_bytes = 0;
  std::vector<PlyProperty> properties;
};

size_t ScalarBytes(const std::string& t, const std::string& source) {
  if (t == "float" || t == "float32" || t == "int" || t == "int32" || t == "uint" || t == "uint32") return 4;
  if (t == "double" || t == "float64") return 8;
  if (t == "uchar" || t == "uint8" || t == "char" || t == "int8") return 1;
  if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
  throw Error(StrCat(source, ": unsupported PLY property type '", t, "'"));
}

VertexLayout ReadVertexLayout(const std::string& ply, const std::string& source) {
  const size_t end = ply.find("end_header\n");
  if (ply.rfind("ply\n", 0) != 0 || end == std::string::npos) throw Error(StrCat(source, ": not a PLY file"));
  std::stringstream header(ply.substr(0, end));
  std::string line;
  VertexLayout layout;
  bool little_endian = false;
  while (std::getline(header, line)) {
    std::stringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> word;
      little_endian = word == "binary_little_endian";
    } else if (word == "element") {
      std::string name;
      words >> name >> layout.count;
      if (name != "vertex") throw Error(StrCat(source, ": unexpected PLY element '", name, "'"));
    } else if (word == "property") {
      PlyProperty p;
      words >> p.type >> p.name;
      layout.properties.push_back(p);
    }
  }
  if (!little_endian) throw Error(StrCat(source, ": expected binary_little_endian PLY"));
  for (const PlyProperty& p : layout.properties) layout.row_bytes += ScalarBytes(p.type, source);
  layout.body = end + std::strlen("end_header\n");
  const size_t rows_there = (ply.size() - layout.body) / std::max<size_t>(layout.row_bytes, 1);
  if (layout.row_bytes == 0 || rows_there < layout.count) {
    throw Error(StrCat(source, ": PLY says ", layout.count, " rows but holds ", rows_there));
  }
  return layout;
}

// The `wanted` properties of every row, as doubles.
std::vector<std::vector<double>> VertexTable(const std::string& ply, const std::string& source,
                                             const std::vector<std::string>& wanted) {
  const VertexLayout layout = ReadVertexLayout(ply, source);
  const std::vector<PlyProperty>& properties = layout.properties;
  const size_t count = layout.count, body = layout.body, row_bytes = layout.row_bytes;
  const auto size_of = [&](const std::string& t) { return ScalarBytes(t, source); };
  std::vector<int> column(wanted.size(), -1);
  std::vector<size_t> offset(properties.size(), 0);
  for (size_t i = 0, o = 0; i < properties.size(); o += size_of(properties[i].type), ++i) {
    offset[i] = o;
    for (size_t w = 0; w < wanted.size(); ++w) {
      if (properties[i].name == wanted[w]) column[w] = static_cast<int>(i);
    }
  }
  for (size_t w = 0; w < wanted.size(); ++w) {
    if (column[w] < 0) throw Error(StrCat(source, ": PLY has no property '", wanted[w], "'"));
  }
  std::vector<std::vector<double>> rows(count, std::vector<double>(wanted.size()));
  for (size_t r = 0; r < count; ++r) {
    const char* row = ply.data() + body + r * row_bytes;
    for (size_t w = 0; w < wanted.size(); ++w) {
      const PlyProperty& p = properties[static_cast<size_t>(column[w])];
      const char* at = row + offset[static_cast<size_t>(column[w])];
      double v = 0;
      if (p.type == "float" || p.type == "float32") { float f; std::memcpy(&f, at, 4); v = f; }
      else if (p.type == "double" || p.type == "float64") std::memcpy(&v, at, 8);
      else if (p.type == "int" || p.type == "int32") { int32_t i; std::memcpy(&i, at, 4); v = i; }
      else if (p.type == "uint" || p.type == "uint32") { uint32_t i; std::memcpy(&i, at, 4); v = i; }
      else if (p.type == "short" || p.type == "int16") { int16_t i; std::memcpy(&i, at, 2); v = i; }
      else if (p.type == "ushort" || p.type == "uint16") { uint16_t i; std::memcpy(&i, at, 2); v = i; }
      else if (p.type == "char" || p.type == "int8") { int8_t i; std::memcpy(&i, at, 1); v = i; }
      else { uint8_t i; std::memcpy(&i, at, 1); v = i; }
      rows[r][w] = v;
    }
  }
  return rows;
}

// A table's track id: a whole number >= 0 (stored as int or uint; as float it must still
// be whole).
int64_t TrackId(double id, const std::string& source, const char* row_kind, size_t row) {
  if (!(id >= 0.0) || id > 9.0e15 || id != std::floor(id)) {
    throw Error(StrCat(source, ": ", row_kind, " ", row, " has track id ", id, " (must be a whole number >= 0)"));
  }
  return static_cast<int64_t>(id);
}

}  // namespace

const AgisoftCamera* AgisoftChunk::FindCamera(int camera_id) const {
  for (const AgisoftCamera& c : cameras) {
    if (c.id == camera_id) return &c;
  }
  return nullptr;
}

const AgisoftSensor* AgisoftChunk::FindSensor(int sensor_id) const {
  for (const AgisoftSensor& s : sensors) {
    if (s.id == sensor_id) return &s;
  }
  return nullptr;
}

Similarity3 AgisoftChunk::WorldFromChunkFor(const AgisoftCamera& camera) const {
  if (const auto c = components.find(camera.component_id); c != components.end()) return c->second;
  return world_from_chunk.value_or(Similarity3{});
}

AgisoftChunk ParseAgisoftChunk(const std::string& xml, const std::string& source) {
  const pugi::xml_document doc = ParseXml(xml, source);
  pugi::xml_node chunk = doc.child("chunk");
  if (!chunk) chunk = doc.child("document").child("chunk");
  if (!chunk) throw Error(StrCat(source, ": no <chunk> element"));
  return ParseChunkNode(chunk, source);
}

AgisoftDocument ParseAgisoftDocument(const std::string& xml, const std::string& source) {
  const pugi::xml_document doc = ParseXml(xml, source);
  const pugi::xml_node root = doc.child("document");
  if (!root) throw Error(StrCat(source, ": no <document> element (not an Agisoft project?)"));
  AgisoftDocument out;
  out.version = root.attribute("version").as_string();
  if (const pugi::xml_node single = root.child("chunk")) {  // cameras.xml export
    out.chunks.push_back(ParseChunkNode(single, source));
    out.active_chunk_id = out.chunks.back().id;
    return out;
  }
  const pugi::xml_node chunks = root.child("chunks");
  if (!chunks) throw Error(StrCat(source, ": <document> has no <chunks>"));
  out.active_chunk_id = chunks.attribute("active_id").as_int(-1);
  for (const pugi::xml_node c : chunks.children("chunk")) {
    if (const pugi::xml_attribute path = c.attribute("path")) {
      out.chunk_paths[c.attribute("id").as_int(0)] = path.as_string();
    } else {
      out.chunks.push_back(ParseChunkNode(c, source));
    }
  }
  if (out.chunks.empty() && out.chunk_paths.empty()) throw Error(StrCat(source, ": the project has no chunks"));
  return out;
}

AgisoftFrame ParseAgisoftFrame(const std::string& xml, const std::string& source) {
  const pugi::xml_document doc = ParseXml(xml, source);
  const pugi::xml_node frame = doc.child("frame");
  if (!frame) throw Error(StrCat(source, ": no <frame> element"));
  return FrameOf(frame);
}

AgisoftTiePointTables ParseAgisoftPointCloudIndex(const std::string& xml, const std::string& source) {
  const pugi::xml_document doc = ParseXml(xml, source);
  const pugi::xml_node cloud = doc.child("point_cloud");
  if (!cloud) throw Error(StrCat(source, ": no <point_cloud> element (not a tie point archive)"));
  AgisoftTiePointTables tables = TablesOf(cloud);
  if (tables.points.empty()) throw Error(StrCat(source, ": <point_cloud> names no <points path>"));
  return tables;
}

std::map<int, std::string> ParseAgisoftMaskIndex(const std::string& xml, const std::string& source) {
  const pugi::xml_document doc = ParseXml(xml, source);
  const pugi::xml_node masks = doc.child("masks");
  if (!masks) throw Error(StrCat(source, ": no <masks> element (not a mask archive)"));
  std::map<int, std::string> members;
  for (const pugi::xml_node m : masks.children("mask")) {
    const int camera = m.attribute("camera_id").as_int(-1);
    const std::string path = m.attribute("path").as_string();
    if (camera < 0 || path.empty()) throw Error(StrCat(source, ": a <mask> needs camera_id and path"));
    members[camera] = path;
  }
  return members;
}

std::string ParseAgisoftModelIndex(const std::string& xml, const std::string& source) {
  const pugi::xml_document doc = ParseXml(xml, source);
  const pugi::xml_node model = doc.child("model");
  if (!model) throw Error(StrCat(source, ": no <model> element (not a model archive)"));
  const std::string path = model.child("mesh").attribute("path").as_string();
  if (path.empty()) throw Error(StrCat(source, ": <model> names no <mesh path>"));
  return path;
}

std::string ParsePsxStub(const std::string& xml, const std::string& source, const std::string& project_name) {
  const pugi::xml_document doc = ParseXml(xml, source);
  std::string path = doc.child("document").attribute("path").as_string();
  if (path.empty()) throw Error(StrCat(source, ": not a Metashape .psx (no <document path>)"));
  const std::string key = "{projectname}";
  for (size_t at = path.find(key); at != std::string::npos; at = path.find(key)) path.replace(at, key.size(), project_name);
  return path;
}

std::vector<AgisoftTiePoint> ParseAgisoftPoints(const std::string& ply, const std::string& source) {
  std::vector<AgisoftTiePoint> points;
  const std::vector<std::vector<double>> rows = VertexTable(ply, source, {"x", "y", "z", "id"});
  points.reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Vector3d xyz(rows[r][0], rows[r][1], rows[r][2]);
    if (!xyz.allFinite()) throw Error(StrCat(source, ": point ", r, " is not finite"));
    points.push_back({xyz, TrackId(rows[r][3], source, "point", r)});
  }
  return points;
}

std::vector<AgisoftProjection> ParseAgisoftProjections(const std::string& ply, const std::string& source) {
  std::vector<AgisoftProjection> projections;
  const std::vector<std::vector<double>> rows = VertexTable(ply, source, {"x", "y", "id"});
  projections.reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Vector2d xy(rows[r][0], rows[r][1]);
    if (!xy.allFinite()) throw Error(StrCat(source, ": projection ", r, " is not finite"));
    projections.push_back({xy, TrackId(rows[r][2], source, "projection", r)});
  }
  return projections;
}

size_t CountAgisoftTracks(const std::string& ply, const std::string& source) {
  return ReadVertexLayout(ply, source).count;
}

}  // namespace ulr
