// The proxy mesh as binary glTF 2.0 (.glb, Khronos glTF 2.0 specification, section 4.4):
// one mesh of float positions and normals and uint32 triangles, as the web viewer loads
// it and other tools (Blender, three.js, model viewers) open it.
#pragma once

#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "io/geometry/mesh.h"

namespace ulr {

// The mesh re-centred on `origin` (subtracted in double before the positions become
// float), the node translated back by `origin`, so other tools place it where the
// bundle has it. Normals from the mesh, or area-weighted vertex normals when it has none.
std::string GlbBytes(const TriangleMesh& mesh, const Eigen::Vector3d& origin);

// What GlbBytes wrote: the positions (float, re-centred) plus the node's translation,
// normals and faces. Strict: throws ulr::Error naming `file` for anything but a glb with
// one triangle mesh of that form (bad magic, lengths, chunk types, accessors, indices).
struct GlbMesh {
  TriangleMesh mesh;           // positions in the frame the node's translation leads to
  Eigen::Vector3d translation; // the node's translation (the re-centring offset)
};
GlbMesh ParseGlb(const std::string& bytes, const std::filesystem::path& file);

}  // namespace ulr
