#include "io/agisoft/agisoft_project.h"

#include <pugixml.hpp>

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
  for (const pugi::xml_node frame : chunk.child("frames").children("frame")) {
    if (const pugi::xml_attribute path = frame.attribute("path")) {
      out.frame_paths[frame.attribute("id").as_string("0")] = path.as_string();
      continue;
    }
    for (const pugi::xml_node c : frame.child("cameras").children("camera")) {
      const int id = c.attribute("camera_id").as_int(-1);
      for (AgisoftCamera& camera : out.cameras) {
        if (camera.id == id) camera.photo_path = c.child("photo").attribute("path").as_string();
      }
    }
    const pugi::xml_node cloud = frame.child("point_cloud");
    out.tie_points_path = cloud.child("points").attribute("path").as_string();
    for (const pugi::xml_node p : cloud.children("projections")) {
      out.projections_paths[p.attribute("camera_id").as_int(-1)] = p.attribute("path").as_string();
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

// Binary little-endian PLY with one vertex element of scalar properties -> rows of doubles.
std::vector<std::vector<double>> VertexTable(const std::string& ply, const std::string& source,
                                             const std::vector<std::string>& wanted) {
  const size_t end = ply.find("end_header\n");
  if (ply.rfind("ply\n", 0) != 0 || end == std::string::npos) throw Error(StrCat(source, ": not a PLY file"));
  std::stringstream header(ply.substr(0, end));
  std::string line;
  size_t count = 0;
  bool little_endian = false;
  struct Property {
    std::string name;
    std::string type;
  };
  std::vector<Property> properties;
  while (std::getline(header, line)) {
    std::stringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> word;
      little_endian = word == "binary_little_endian";
    } else if (word == "element") {
      std::string name;
      words >> name >> count;
      if (name != "vertex") throw Error(StrCat(source, ": unexpected PLY element '", name, "'"));
    } else if (word == "property") {
      Property p;
      words >> p.type >> p.name;
      properties.push_back(p);
    }
  }
  if (!little_endian) throw Error(StrCat(source, ": expected binary_little_endian PLY"));
  const auto size_of = [&](const std::string& t) -> size_t {
    if (t == "float" || t == "float32" || t == "int" || t == "int32" || t == "uint" || t == "uint32") return 4;
    if (t == "double" || t == "float64") return 8;
    if (t == "uchar" || t == "uint8" || t == "char" || t == "int8") return 1;
    if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
    throw Error(StrCat(source, ": unsupported PLY property type '", t, "'"));
  };
  size_t row_bytes = 0;
  for (const Property& p : properties) row_bytes += size_of(p.type);
  const size_t body = end + std::strlen("end_header\n");
  if (row_bytes == 0 || (ply.size() - body) / row_bytes < count) {
    throw Error(StrCat(source, ": PLY says ", count, " rows but holds ", (ply.size() - body) / std::max<size_t>(row_bytes, 1)));
  }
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
      const Property& p = properties[static_cast<size_t>(column[w])];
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

}  // namespace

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

std::map<int, std::string> ParseAgisoftFramePhotos(const std::string& xml, const std::string& source) {
  const pugi::xml_document doc = ParseXml(xml, source);
  const pugi::xml_node frame = doc.child("frame");
  if (!frame) throw Error(StrCat(source, ": no <frame> element"));
  std::map<int, std::string> photos;
  for (const pugi::xml_node c : frame.child("cameras").children("camera")) {
    photos[c.attribute("camera_id").as_int(-1)] = c.child("photo").attribute("path").as_string();
  }
  return photos;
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
  for (const auto& row : VertexTable(ply, source, {"x", "y", "z", "id"})) {
    points.push_back({Eigen::Vector3d(row[0], row[1], row[2]), static_cast<int64_t>(row[3])});
  }
  return points;
}

std::vector<AgisoftProjection> ParseAgisoftProjections(const std::string& ply, const std::string& source) {
  std::vector<AgisoftProjection> projections;
  for (const auto& row : VertexTable(ply, source, {"x", "y", "id"})) {
    projections.push_back({Eigen::Vector2d(row[0], row[1]), static_cast<int64_t>(row[2])});
  }
  return projections;
}

}  // namespace ulr
