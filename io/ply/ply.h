// Stanford PLY meshes and point clouds (format version 1.0: ascii and binary, either
// byte order).
//
// Reading keeps what a TriangleMesh holds and skips the rest: vertex x/y/z (any scalar
// type), nx/ny/nz, red/green/blue, and the face list `vertex_indices` (or
// `vertex_index`), with polygons triangulated as fans. A file without a face element is
// a point cloud and yields no faces. Every malformed input throws ulr::Error naming the
// file and the problem; sizes in the header are checked against the file size before
// anything is allocated.
#pragma once

#include <filesystem>
#include <string>

#include "io/geometry/mesh.h"

namespace ulr {

enum class PlyFormat {
  kBinaryLittleEndian,  // double positions and normals: exact
  kAscii,               // the same, as text with 17 digits
  // float positions and normals, binary, and no face element when there are no faces:
  // the point-cloud layout COLMAP's poisson_mesher (PoissonRecon) accepts.
  kBinaryFloatPoints,
};

struct PlyReadOptions {
  // Vertices with a non-finite coordinate or normal, and the faces that use them, are
  // left out instead of failing the read: COLMAP's poisson_mesher now and then writes
  // one (NaN), and one bad vertex of 40000 must not fail a reconstruction.
  bool drop_non_finite = false;
};

// Throws ulr::Error naming the file and what is wrong. `dropped`, if given: how many
// vertices drop_non_finite left out.
TriangleMesh ReadPly(const std::filesystem::path& path, const PlyReadOptions& options = {},
                     size_t* dropped = nullptr);

// The same from bytes held in memory (an archive's member); `source` names them in
// errors ("model.zip:mesh.ply").
TriangleMesh ReadPlyBytes(std::string bytes, const std::string& source, const PlyReadOptions& options = {});

// Writes positions (and normals, if any) as double, colours (if any) as uchar
// red/green/blue, faces as `list uchar uint vertex_indices`, so ReadPly gives back the
// identical mesh. ASCII uses 17 significant digits, which round-trips every double.
// The file is written next to `path` under a temporary name and renamed over it, so
// readers never see a half-written mesh. Throws ulr::Error on an inconsistent mesh
// (attribute count mismatch, face index out of range, non-finite values) or I/O failure.
void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh,
              PlyFormat format = PlyFormat::kBinaryLittleEndian);

}  // namespace ulr
