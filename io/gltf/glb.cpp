#include "io/gltf/glb.h"

#include <cstring>

#include <nlohmann/json.hpp>

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kGlbJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kGlbBinChunk = 0x004E4942;   // "BIN\0"
constexpr int kGlbFloat = 5126;
constexpr int kGlbUnsignedInt = 5125;

void AppendGlbU32(std::string& out, uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);  // glb is little-endian, as every platform ulr builds for
  out.append(b, 4);
}

template <typename T>
void AppendGlbRaw(std::string& out, const T* data, size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

uint32_t ReadGlbU32(const std::string& bytes, size_t at) {
  uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

}  // namespace

std::string GlbBytes(const TriangleMesh& mesh, const Eigen::Vector3d& origin) {
  internal::CheckFaceIndices(mesh, "glb");
  const std::vector<Eigen::Vector3d> normals =
      mesh.normals.size() == mesh.vertices.size() ? mesh.normals : VertexNormals(mesh);
  std::vector<float> positions, unit_normals;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(3e38f), hi = Eigen::Vector3f::Constant(-3e38f);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f p = (mesh.vertices[i] - origin).cast<float>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    const Eigen::Vector3d n = normals[i].norm() > 0.0 ? normals[i].normalized() : Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 3; ++k) {
      positions.push_back(p[k]);
      unit_normals.push_back(static_cast<float>(n[k]));
    }
  }
  std::vector<uint32_t> indices;
  for (const auto& f : mesh.faces) indices.insert(indices.end(), f.begin(), f.end());

  std::string bin;
  AppendGlbRaw(bin, positions.data(), positions.size());
  AppendGlbRaw(bin, unit_normals.data(), unit_normals.size());
  AppendGlbRaw(bin, indices.data(), indices.size());
  const size_t vertex_bytes = positions.size() * sizeof(float);
  const size_t count = mesh.vertices.size();
  nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "ulr export-web"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", "proxy"}, {"translation", {origin.x(), origin.y(), origin.z()}}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}, {"mode", 4}}}}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", kGlbFloat}, {"count", count}, {"type", "VEC3"},
         {"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}},
        {{"bufferView", 1}, {"componentType", kGlbFloat}, {"count", count}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", kGlbUnsignedInt}, {"count", indices.size()}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", vertex_bytes}, {"target", 34962}},
        {{"buffer", 0}, {"byteOffset", vertex_bytes}, {"byteLength", vertex_bytes}, {"target", 34962}},
        {{"buffer", 0}, {"byteOffset", 2 * vertex_bytes}, {"byteLength", indices.size() * 4}, {"target", 34963}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
  };
  std::string json = gltf.dump();
  while (json.size() % 4 != 0) json.push_back(' ');  // chunks are 4-byte aligned
  while (bin.size() % 4 != 0) bin.push_back('\0');
  std::string out;
  AppendGlbU32(out, kGlbMagic);
  AppendGlbU32(out, 2);
  AppendGlbU32(out, static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  AppendGlbU32(out, static_cast<uint32_t>(json.size()));
  AppendGlbU32(out, kGlbJsonChunk);
  out += json;
  AppendGlbU32(out, static_cast<uint32_t>(bin.size()));
  AppendGlbU32(out, kGlbBinChunk);
  out += bin;
  return out;
}

GlbMesh ParseGlb(const std::string& bytes, const std::filesystem::path& file) {
  auto fail = [&](const std::string& what) { ThrowIn(file, StrCat("not a glb ulr reads: ", what)); };
  if (bytes.size() < 20 || ReadGlbU32(bytes, 0) != kGlbMagic) fail("no glTF magic");
  if (ReadGlbU32(bytes, 4) != 2) fail("not glTF version 2");
  if (ReadGlbU32(bytes, 8) != bytes.size()) fail("the header's length is not the file's");
  const size_t json_length = ReadGlbU32(bytes, 12);
  if (ReadGlbU32(bytes, 16) != kGlbJsonChunk || json_length > bytes.size() - 20) fail("bad JSON chunk");
  const size_t bin_at = 20 + json_length;
  if (bin_at + 8 > bytes.size() || ReadGlbU32(bytes, bin_at + 4) != kGlbBinChunk) fail("no BIN chunk");
  const size_t bin_length = ReadGlbU32(bytes, bin_at);
  if (bin_length > bytes.size() - bin_at - 8) fail("the BIN chunk runs past the end");
  const char* bin = bytes.data() + bin_at + 8;
  nlohmann::json gltf;
  try {
    gltf = nlohmann::json::parse(bytes.substr(20, json_length));
  } catch (const nlohmann::json::exception& e) {
    fail(StrCat("its JSON: ", e.what()));
  }
  GlbMesh out;
  try {
    const auto& t = gltf.at("nodes").at(0).at("translation");
    out.translation = {t.at(0).get<double>(), t.at(1).get<double>(), t.at(2).get<double>()};
    const auto& primitive = gltf.at("meshes").at(0).at("primitives").at(0);
    if (primitive.value("mode", 4) != 4) fail("not triangles");
    // The bytes of accessor `index`, checked against the BIN chunk: count x components of `type`.
    auto accessor = [&](int index, int component_type, int components) -> std::pair<const char*, size_t> {
      const auto& a = gltf.at("accessors").at(index);
      const auto& view = gltf.at("bufferViews").at(a.at("bufferView").get<int>());
      if (a.at("componentType").get<int>() != component_type) fail(StrCat("accessor ", index, ": component type"));
      const size_t count = a.at("count").get<size_t>();
      const size_t offset = view.value("byteOffset", size_t{0}) + a.value("byteOffset", size_t{0});
      const size_t length = count * components * 4;
      if (count > bin_length || offset > bin_length || length > bin_length - offset ||
          length > view.at("byteLength").get<size_t>()) {
        fail(StrCat("accessor ", index, " runs past its buffer"));
      }
      return {bin + offset, count};
    };
    const auto [positions, vertex_count] = accessor(primitive.at("attributes").at("POSITION").get<int>(), kGlbFloat, 3);
    const auto [normals, normal_count] = accessor(primitive.at("attributes").at("NORMAL").get<int>(), kGlbFloat, 3);
    const auto [indices, index_count] = accessor(primitive.at("indices").get<int>(), kGlbUnsignedInt, 1);
    if (normal_count != vertex_count || index_count % 3 != 0) fail("normals or indices do not match the positions");
    for (size_t i = 0; i < vertex_count; ++i) {
      float p[3], n[3];
      std::memcpy(p, positions + i * 12, 12);
      std::memcpy(n, normals + i * 12, 12);
      out.mesh.vertices.emplace_back(p[0], p[1], p[2]);
      out.mesh.normals.emplace_back(n[0], n[1], n[2]);
    }
    for (size_t f = 0; f < index_count / 3; ++f) {
      std::array<uint32_t, 3> face;
      std::memcpy(face.data(), indices + f * 12, 12);
      out.mesh.faces.push_back(face);
    }
  } catch (const nlohmann::json::exception& e) {
    fail(StrCat("its JSON: ", e.what()));
  }
  internal::CheckFaceIndices(out.mesh, file.string().c_str());
  return out;
}

}  // namespace ulr
