#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/ply/ply.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

// Refuse meshes ReadPly would reject (or misread) rather than write them.
void CheckWritable(const fs::path& path, const TriangleMesh& mesh) {
  const size_t num_vertices = mesh.vertices.size();
  if (!mesh.normals.empty() && mesh.normals.size() != num_vertices) {
    ThrowIn(path, StrCat("cannot write: ", mesh.normals.size(), " normals for ", num_vertices,
                         " vertices"));
  }
  if (!mesh.colors.empty() && mesh.colors.size() != num_vertices) {
    ThrowIn(path, StrCat("cannot write: ", mesh.colors.size(), " colors for ", num_vertices,
                         " vertices"));
  }
  for (size_t i = 0; i < num_vertices; ++i) {
    if (!mesh.vertices[i].allFinite()) {
      ThrowIn(path, StrCat("cannot write: non-finite vertex coordinate at vertex ", i));
    }
  }
  for (size_t i = 0; i < mesh.normals.size(); ++i) {
    if (!mesh.normals[i].allFinite()) {
      ThrowIn(path, StrCat("cannot write: non-finite normal at vertex ", i));
    }
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (const uint32_t index : mesh.faces[f]) {
      if (index >= num_vertices) {
        ThrowIn(path, StrCat("cannot write: face ", f, ": vertex index ", index, " out of range (",
                             num_vertices, " vertices)"));
      }
    }
  }
}

template <typename T>
void AppendLittleEndian(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

void AppendAscii(std::string& out, double value) {
  char text[32];  // "-1.2345678901234567e-308" is the longest
  const auto [end, error] =
      std::to_chars(text, text + sizeof(text), value, std::chars_format::general, 17);
  (void)error;  // cannot fail: the buffer fits every double at 17 digits
  out.append(text, end);
}

void AppendAscii(std::string& out, uint32_t value) {
  char text[16];
  const auto [end, error] = std::to_chars(text, text + sizeof(text), value);
  (void)error;
  out.append(text, end);
}

}  // namespace

void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh, PlyFormat format) {
  CheckWritable(path, mesh);
  const bool ascii = format == PlyFormat::kAscii;
  const bool single = format == PlyFormat::kBinaryFloatPoints;
  const char* scalar = single ? "float" : "double";
  const bool has_normals = !mesh.normals.empty();
  const bool has_colors = !mesh.colors.empty();

  AtomicFile writer(path);
  std::string& out = writer.buffer();
  out += StrCat("ply\nformat ", ascii ? "ascii" : "binary_little_endian",
                " 1.0\ncomment written by ulr\nelement vertex ", mesh.vertices.size(), "\nproperty ", scalar,
                " x\nproperty ", scalar, " y\nproperty ", scalar, " z\n");
  if (has_normals) {
    out += StrCat("property ", scalar, " nx\nproperty ", scalar, " ny\nproperty ", scalar, " nz\n");
  }
  if (has_colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  // Always declare the face element, even when empty: the file then says explicitly
  // that the mesh has no faces rather than looking like a bare point cloud format.
  if (!(single && mesh.faces.empty())) {
    out += StrCat("element face ", mesh.faces.size(), "\nproperty list uchar uint vertex_indices\n");
  }
  out += "end_header\n";

  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    if (ascii) {
      for (int k = 0; k < 3; ++k) {
        if (k > 0) out += ' ';
        AppendAscii(out, v[k]);
      }
      if (has_normals) {
        for (int k = 0; k < 3; ++k) {
          out += ' ';
          AppendAscii(out, mesh.normals[i][k]);
        }
      }
      if (has_colors) {
        for (const uint8_t channel : mesh.colors[i]) {
          out += ' ';
          AppendAscii(out, uint32_t{channel});
        }
      }
      out += '\n';
    } else if (single) {
      for (int k = 0; k < 3; ++k) AppendLittleEndian(out, static_cast<float>(v[k]));
      if (has_normals) {
        for (int k = 0; k < 3; ++k) AppendLittleEndian(out, static_cast<float>(mesh.normals[i][k]));
      }
      if (has_colors) {
        for (const uint8_t channel : mesh.colors[i]) AppendLittleEndian(out, channel);
      }
    } else {
      for (int k = 0; k < 3; ++k) AppendLittleEndian(out, v[k]);
      if (has_normals) {
        for (int k = 0; k < 3; ++k) AppendLittleEndian(out, mesh.normals[i][k]);
      }
      if (has_colors) {
        for (const uint8_t channel : mesh.colors[i]) AppendLittleEndian(out, channel);
      }
    }
    writer.FlushIfFull();
  }
  for (const auto& face : mesh.faces) {
    if (ascii) {
      out += '3';
      for (const uint32_t index : face) {
        out += ' ';
        AppendAscii(out, index);
      }
      out += '\n';
    } else {
      AppendLittleEndian(out, uint8_t{3});
      for (const uint32_t index : face) AppendLittleEndian(out, index);
    }
    writer.FlushIfFull();
  }
  writer.Commit();
}

}  // namespace ulr
