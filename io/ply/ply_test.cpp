#include "io/ply/ply.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "io/core/error.h"
#include "io/geometry/mesh.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------
// Helpers.

// A fresh directory for one test, removed with its contents at the end.
class ScopedTempDir {
 public:
  ScopedTempDir() {
    static int counter = 0;
    std::random_device random;
    path_ = fs::temp_directory_path() /
            StrCat("ulr_ply_test_", ::getpid(), "_", counter++, "_", random());
    fs::create_directories(path_);
  }
  ~ScopedTempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;

  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Byte strings of hand-written PLY files: a text header followed by binary values in
// either byte order.
class Bytes {
 public:
  explicit Bytes(std::string_view header, bool big_endian = false)
      : data_(header), big_endian_(big_endian) {}

  template <typename T>
  Bytes& Put(T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big_endian_ != (std::endian::native == std::endian::big)) {
      std::reverse(raw, raw + sizeof(T));
    }
    data_.append(raw, sizeof(T));
    return *this;
  }

  const std::string& str() const { return data_; }

 private:
  std::string data_;
  bool big_endian_;
};

class TempDirTest : public testing::Test {
 protected:
  fs::path WriteFile(std::string_view name, std::string_view bytes) const {
    const fs::path path = dir_.path() / name;
    std::ofstream file(path, std::ios::binary);
    file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    EXPECT_TRUE(file.good());
    return path;
  }

  std::vector<fs::path> ListDir() const {
    std::vector<fs::path> entries;
    for (const auto& entry : fs::directory_iterator(dir_.path())) entries.push_back(entry.path());
    return entries;
  }

  ScopedTempDir dir_;
};

// The message of the ulr::Error ReadPly throws; other exceptions escape and fail.
std::string ReadError(const fs::path& path) {
  try {
    ReadPly(path);
  } catch (const Error& error) {
    return error.what();
  }
  return "<no error>";
}

bool Contains(std::string_view text, std::string_view part) {
  return text.find(part) != std::string_view::npos;
}

// Reading `path` throws ulr::Error whose message names the file and `key`.
void ExpectReadError(const fs::path& path, std::string_view key) {
  SCOPED_TRACE(StrCat("expecting '", key, "' for ", path.filename().string()));
  EXPECT_THROW(ReadPly(path), Error);
  const std::string message = ReadError(path);
  EXPECT_TRUE(Contains(message, path.filename().string())) << message;
  EXPECT_TRUE(Contains(message, key)) << message;
}

bool BitEqual(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

bool BitEqual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return BitEqual(a.x(), b.x()) && BitEqual(a.y(), b.y()) && BitEqual(a.z(), b.z());
}

using Face = std::array<uint32_t, 3>;

// The unit cube [0,1]^3, two triangles per side, counter-clockwise seen from outside.
// Vertex i is at (i & 1, (i >> 1) & 1, (i >> 2) & 1).
TriangleMesh UnitCube() {
  TriangleMesh mesh;
  for (uint32_t i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  }
  const Eigen::Vector3d center(0.5, 0.5, 0.5);
  for (int axis = 0; axis < 3; ++axis) {
    for (uint32_t side = 0; side < 2; ++side) {
      // The side's corners in cyclic order in the (u, w) plane.
      const int u = (axis + 1) % 3;
      const int w = (axis + 2) % 3;
      std::array<uint32_t, 4> quad;
      const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (int k = 0; k < 4; ++k) {
        quad[k] = (side << axis) | (uint32_t(uv[k][0]) << u) | (uint32_t(uv[k][1]) << w);
      }
      const Eigen::Vector3d& a = mesh.vertices[quad[0]];
      const Eigen::Vector3d normal = (mesh.vertices[quad[1]] - a).cross(mesh.vertices[quad[2]] - a);
      if (normal.dot(a - center) < 0) std::reverse(quad.begin(), quad.end());
      mesh.faces.push_back({quad[0], quad[1], quad[2]});
      mesh.faces.push_back({quad[0], quad[2], quad[3]});
    }
  }
  return mesh;
}

// The unit cube with a vertex at the centre of each side and four triangles around
// it: symmetric, so area weighting gives every corner the exact diagonal normal.
TriangleMesh SymmetricUnitCube() {
  const TriangleMesh cube = UnitCube();
  TriangleMesh mesh;
  mesh.vertices = cube.vertices;
  for (size_t f = 0; f < cube.faces.size(); f += 2) {
    // Faces f and f + 1 are the two halves of one side: the quad is a0 a1 a2 b2.
    const std::array<uint32_t, 4> quad = {cube.faces[f][0], cube.faces[f][1], cube.faces[f][2],
                                          cube.faces[f + 1][2]};
    Eigen::Vector3d middle = Eigen::Vector3d::Zero();
    for (const uint32_t i : quad) middle += 0.25 * cube.vertices[i];
    const auto m = static_cast<uint32_t>(mesh.vertices.size());
    mesh.vertices.push_back(middle);
    for (int k = 0; k < 4; ++k) mesh.faces.push_back({quad[k], quad[(k + 1) % 4], m});
  }
  return mesh;
}

// ---------------------------------------------------------------------------------
// Mesh helpers.

TEST(MeshTest, BoundingBoxOfUnitCube) {
  const Aabb box = BoundingBox(UnitCube());
  EXPECT_EQ(box.min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(box.max, Eigen::Vector3d(1, 1, 1));
}

TEST(MeshTest, BoundingBoxIncludesUnreferencedVertices) {
  TriangleMesh points;
  points.vertices = {{3, -1, 2}, {-4, 5, 0.5}};
  const Aabb box = BoundingBox(points);
  EXPECT_EQ(box.min, Eigen::Vector3d(-4, -1, 0.5));
  EXPECT_EQ(box.max, Eigen::Vector3d(3, 5, 2));
}

TEST(MeshTest, BoundingBoxOfEmptyMeshThrows) { EXPECT_THROW(BoundingBox(TriangleMesh{}), Error); }

TEST(MeshTest, SurfaceAreaOfUnitCubeIsSix) {
  EXPECT_DOUBLE_EQ(SurfaceArea(UnitCube()), 6.0);
  EXPECT_DOUBLE_EQ(SurfaceArea(SymmetricUnitCube()), 6.0);
  EXPECT_EQ(SurfaceArea(TriangleMesh{}), 0.0);
}

TEST(MeshTest, CubeFacesAreCounterClockwiseFromOutside) {
  const TriangleMesh cube = UnitCube();
  const Eigen::Vector3d center(0.5, 0.5, 0.5);
  for (const Face& f : cube.faces) {
    const Eigen::Vector3d& a = cube.vertices[f[0]];
    const Eigen::Vector3d n = (cube.vertices[f[1]] - a).cross(cube.vertices[f[2]] - a);
    EXPECT_GT(n.dot(a - center), 0.0);
  }
}

TEST(MeshTest, VertexNormalsOfUnitCubePointOutwards) {
  const TriangleMesh cube = UnitCube();
  const std::vector<Eigen::Vector3d> normals = VertexNormals(cube);
  ASSERT_EQ(normals.size(), 8u);
  const Eigen::Vector3d center(0.5, 0.5, 0.5);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(normals[i].norm(), 1.0, 1e-12);
    // Area weighting over an asymmetric split tilts a corner normal by at most
    // acos(4 / sqrt(18)) ~ 19 degrees from the diagonal.
    EXPECT_GT(normals[i].dot((cube.vertices[i] - center).normalized()), 0.94) << i;
  }
}

TEST(MeshTest, VertexNormalsOfSymmetricCubeAreCornerDiagonals) {
  const TriangleMesh cube = SymmetricUnitCube();
  const std::vector<Eigen::Vector3d> normals = VertexNormals(cube);
  ASSERT_EQ(normals.size(), 14u);
  const Eigen::Vector3d center(0.5, 0.5, 0.5);
  for (size_t i = 0; i < normals.size(); ++i) {
    // Corners get the normalized (+-1, +-1, +-1); side centres their side's axis.
    const Eigen::Vector3d expected = (2.0 * (cube.vertices[i] - center)).normalized();
    EXPECT_LT((normals[i] - expected).norm(), 1e-12) << i << ": " << normals[i].transpose();
  }
}

TEST(MeshTest, VertexNormalsAreDefinedWithoutArea) {
  TriangleMesh mesh;
  // 0..2 collinear (zero area), 3 isolated, 4..6 a proper triangle of huge extent
  // whose squared cross product would overflow a double.
  mesh.vertices = {{0, 0, 0}, {1, 1, 1},     {2, 2, 2},    {5, 5, 5},
                   {0, 0, 0}, {1e150, 0, 0}, {0, 1e150, 0}};
  mesh.faces = {{0, 1, 2}, {4, 5, 6}};
  const std::vector<Eigen::Vector3d> normals = VertexNormals(mesh);
  ASSERT_EQ(normals.size(), 7u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(normals[i], Eigen::Vector3d::UnitZ()) << i;
  for (size_t i = 4; i < 7; ++i) {
    EXPECT_TRUE(normals[i].allFinite()) << i;
    EXPECT_NEAR((normals[i] - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12) << i;
  }
}

TEST(MeshTest, HelpersRejectOutOfRangeFaceIndex) {
  TriangleMesh mesh = UnitCube();
  mesh.faces.push_back({0, 1, 8});
  EXPECT_THROW(VertexNormals(mesh), Error);
  EXPECT_THROW(SurfaceArea(mesh), Error);
}

// ---------------------------------------------------------------------------------
// Round trips.

// Doubles that a lossy writer gets wrong: non-terminating binary fractions, extremes,
// subnormals, negative zero, and neighbours of 1.
TriangleMesh AwkwardMesh(bool normals, bool colors) {
  TriangleMesh mesh;
  mesh.vertices = {
      {0.1, 1.0 / 3.0, -2.5e-300},
      {1e300, -0.0, std::numeric_limits<double>::denorm_min()},
      {3.141592653589793, -1234567.891, 9007199254740993.0},
      {std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0), std::numeric_limits<double>::max()},
      {-std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), 2.0 / 3.0}};
  mesh.faces = {{0, 1, 2}, {2, 3, 4}, {4, 3, 0}, {1, 4, 3}};
  if (normals) {
    mesh.normals = {{0.6, 0.8, 0},
                    {1.0 / 7.0, -2.0 / 7.0, 0.9583148474999099},
                    {0, 0, -1},
                    {-0.0, 1e-310, 1},
                    {0.5773502691896258, 0.5773502691896258, -0.5773502691896258}};
  }
  if (colors) {
    mesh.colors = {{0, 0, 0}, {255, 255, 255}, {1, 128, 254}, {17, 34, 51}, {200, 100, 50}};
  }
  return mesh;
}

void ExpectIdentical(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_TRUE(BitEqual(a.vertices[i], b.vertices[i]))
        << i << ": " << a.vertices[i].transpose() << " vs " << b.vertices[i].transpose();
  }
  ASSERT_EQ(a.normals.size(), b.normals.size());
  for (size_t i = 0; i < a.normals.size(); ++i) {
    EXPECT_TRUE(BitEqual(a.normals[i], b.normals[i])) << i;
  }
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.faces, b.faces);
}

class PlyRoundTripTest : public TempDirTest,
                         public testing::WithParamInterface<std::tuple<PlyFormat, bool, bool>> {};

TEST_P(PlyRoundTripTest, IsExact) {
  const auto [format, normals, colors] = GetParam();
  const TriangleMesh mesh = AwkwardMesh(normals, colors);
  const fs::path path = dir_.path() / "mesh.ply";
  WritePly(path, mesh, format);
  ExpectIdentical(ReadPly(path), mesh);
}

TEST_P(PlyRoundTripTest, PointCloudAndEmptyMesh) {
  const auto [format, normals, colors] = GetParam();
  TriangleMesh cloud = AwkwardMesh(normals, colors);
  cloud.faces.clear();
  const fs::path path = dir_.path() / "cloud.ply";
  WritePly(path, cloud, format);
  ExpectIdentical(ReadPly(path), cloud);

  WritePly(path, TriangleMesh{}, format);
  ExpectIdentical(ReadPly(path), TriangleMesh{});
}

std::string LayoutName(const testing::TestParamInfo<PlyRoundTripTest::ParamType>& info) {
  const auto [format, normals, colors] = info.param;
  return StrCat(format == PlyFormat::kAscii ? "Ascii" : "Binary", normals ? "Normals" : "NoNormals",
                colors ? "Colors" : "NoColors");
}

// The "Ply" prefix keeps the instances inside --gtest_filter='Ply*'.
INSTANTIATE_TEST_SUITE_P(Ply, PlyRoundTripTest,
                         testing::Combine(testing::Values(PlyFormat::kBinaryLittleEndian,
                                                          PlyFormat::kAscii),
                                          testing::Bool(), testing::Bool()),
                         LayoutName);

// ---------------------------------------------------------------------------------
// Writing.

using PlyWriteTest = TempDirTest;

using testkit::ReadText;

TEST_F(PlyWriteTest, HeaderDeclaresTheDocumentedLayout) {
  const fs::path path = dir_.path() / "cube.ply";
  TriangleMesh cube = UnitCube();
  cube.normals = VertexNormals(cube);
  cube.colors.assign(cube.vertices.size(), {10, 20, 30});
  WritePly(path, cube);
  const std::string text = ReadText(path);
  const std::string header = text.substr(0, text.find("end_header\n") + 11);
  EXPECT_EQ(header,
            "ply\n"
            "format binary_little_endian 1.0\n"
            "comment written by ulr\n"
            "element vertex 8\n"
            "property double x\nproperty double y\nproperty double z\n"
            "property double nx\nproperty double ny\nproperty double nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "element face 12\n"
            "property list uchar uint vertex_indices\n"
            "end_header\n");
  EXPECT_EQ(text.size(), header.size() + 8 * (6 * 8 + 3) + 12 * (1 + 3 * 4));
}

TEST_F(PlyWriteTest, AsciiUsesSeventeenSignificantDigits) {
  TriangleMesh mesh;
  mesh.vertices = {{0.1, 1, -2.5}};
  const fs::path path = dir_.path() / "point.ply";
  WritePly(path, mesh, PlyFormat::kAscii);
  const std::string text = ReadText(path);
  EXPECT_TRUE(Contains(text, "format ascii 1.0\n")) << text;
  EXPECT_TRUE(Contains(text, "end_header\n0.10000000000000001 1 -2.5\n")) << text;
}

TEST_F(PlyWriteTest, ReplacesExistingFileAndLeavesNoTemporaryFiles) {
  const fs::path path = WriteFile("mesh.ply", "old contents");
  WritePly(path, UnitCube());
  EXPECT_EQ(ListDir(), std::vector<fs::path>{path});
  EXPECT_EQ(ReadPly(path).faces, UnitCube().faces);
}

TEST_F(PlyWriteTest, InvalidMeshThrowsAndKeepsExistingFile) {
  const fs::path path = dir_.path() / "mesh.ply";
  WritePly(path, UnitCube());
  const std::string before = ReadText(path);

  TriangleMesh bad_index = UnitCube();
  bad_index.faces.push_back({0, 1, 8});
  TriangleMesh bad_normals = UnitCube();
  bad_normals.normals.resize(3, Eigen::Vector3d::UnitZ());
  TriangleMesh bad_colors = UnitCube();
  bad_colors.colors.resize(9);
  TriangleMesh bad_vertex = UnitCube();
  bad_vertex.vertices[5].y() = std::numeric_limits<double>::quiet_NaN();
  const std::pair<const TriangleMesh*, std::string_view> cases[] = {{&bad_index, "out of range"},
                                                                    {&bad_normals, "normals"},
                                                                    {&bad_colors, "colors"},
                                                                    {&bad_vertex, "non-finite"}};
  for (const auto& [mesh, key] : cases) {
    for (const PlyFormat format : {PlyFormat::kBinaryLittleEndian, PlyFormat::kAscii}) {
      try {
        WritePly(path, *mesh, format);
        ADD_FAILURE() << "no error for " << key;
      } catch (const Error& error) {
        EXPECT_TRUE(Contains(error.what(), "mesh.ply")) << error.what();
        EXPECT_TRUE(Contains(error.what(), key)) << error.what();
      }
    }
  }
  EXPECT_EQ(ReadText(path), before);
  EXPECT_EQ(ListDir(), std::vector<fs::path>{path});
}

TEST_F(PlyWriteTest, UnwritableDirectoryThrowsError) {
  EXPECT_THROW(WritePly(dir_.path() / "missing" / "mesh.ply", UnitCube()), Error);
}

// ---------------------------------------------------------------------------------
// Reading hand-written files.

using PlyReadTest = TempDirTest;

TEST_F(PlyReadTest, Float32Positions) {
  Bytes bytes(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n");
  bytes.Put(0.1f).Put(-1.25f).Put(3e-3f);
  bytes.Put(1.0f).Put(0.0f).Put(-0.0f);
  bytes.Put(65504.5f).Put(1e-40f).Put(7.0f);
  bytes.Put(uint8_t{3}).Put(int32_t{0}).Put(int32_t{1}).Put(int32_t{2});
  const TriangleMesh mesh = ReadPly(WriteFile("float.ply", bytes.str()));
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.vertices[0], Eigen::Vector3d(double{0.1f}, -1.25, double{3e-3f}));
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(double{65504.5f}, double{1e-40f}, 7));
  EXPECT_EQ(mesh.faces, (std::vector<Face>{{0, 1, 2}}));
  EXPECT_TRUE(mesh.normals.empty());
  EXPECT_TRUE(mesh.colors.empty());
}

TEST_F(PlyReadTest, BigEndianMixedTypes) {
  Bytes bytes(
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty double y\nproperty int16 z\n"
      "property float32 nx\nproperty float32 ny\nproperty float32 nz\n"
      "element face 1\nproperty list ushort uint32 vertex_indices\nend_header\n",
      /*big_endian=*/true);
  const double y[3] = {1.0 / 3.0, -1e-200, 12345.678};
  const int16_t z[3] = {-300, 0, 32767};
  for (int i = 0; i < 3; ++i) {
    bytes.Put(0.5f * float(i)).Put(y[i]).Put(z[i]);
    bytes.Put(0.0f).Put(i == 1 ? -1.0f : 1.0f).Put(0.0f);
  }
  bytes.Put(uint16_t{3}).Put(uint32_t{2}).Put(uint32_t{1}).Put(uint32_t{0});
  const TriangleMesh mesh = ReadPly(WriteFile("big.ply", bytes.str()));
  ASSERT_EQ(mesh.vertices.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(mesh.vertices[i], Eigen::Vector3d(0.5 * i, y[i], z[i])) << i;
  }
  ASSERT_EQ(mesh.normals.size(), 3u);
  EXPECT_EQ(mesh.normals[1], Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(mesh.faces, (std::vector<Face>{{2, 1, 0}}));
}

TEST_F(PlyReadTest, PolygonsAreTriangulatedAsFans) {
  const fs::path path = WriteFile("quad.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 5\n"
                                  "property double x\nproperty double y\nproperty double z\n"
                                  "element face 2\nproperty list uchar uint vertex_indices\n"
                                  "end_header\n"
                                  "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n"
                                  "4 0 1 2 3\n"
                                  "5 0 1 2 4 3\n");
  const TriangleMesh mesh = ReadPly(path);
  EXPECT_EQ(mesh.faces, (std::vector<Face>{{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 4}, {0, 4, 3}}));
  EXPECT_DOUBLE_EQ(SurfaceArea(mesh), 1.0 + 1.25);
}

// Elements and properties ulr does not use, in every position, including lists.
constexpr std::string_view kExtrasHeader =
    "element camera 2\n"
    "property float view_px\nproperty list uchar float distortion\n"
    "element vertex 3\n"
    "property float confidence\nproperty double x\nproperty list uchar int neighbours\n"
    "property double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
    "property uchar blue\nproperty uchar alpha\n"
    "element edge 2\n"
    "property int vertex1\nproperty int vertex2\nproperty list uint8 float64 weights\n"
    "element face 2\n"
    "property uchar flags\nproperty list uchar int vertex_indices\n"
    "property list uchar float texcoord\n"
    "element tristrips 1\nproperty list int int vertex_indices\n"
    "element material 0\nproperty list uchar uchar name\n"
    "element empty 1000000000000\n"
    "end_header\n";

void ExpectExtrasMesh(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.vertices[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(-7, 8.5, 9));
  EXPECT_EQ(mesh.colors,
            (std::vector<std::array<uint8_t, 3>>{{10, 20, 30}, {0, 0, 0}, {255, 128, 1}}));
  EXPECT_TRUE(mesh.normals.empty());
  EXPECT_EQ(mesh.faces, (std::vector<Face>{{0, 1, 2}, {2, 1, 0}}));
}

TEST_F(PlyReadTest, SkipsExtraPropertiesAndElementsAscii) {
  const std::string text = StrCat("ply\nformat ascii 1.0\n", kExtrasHeader,
                                  "0.5 2 0.1 0.2\n"
                                  "1.5 0\n"
                                  "0.9 1 3 1 2 2 2 3 10 20 30 255\n"
                                  "0.8 4 0 5 6 0 0 0 0\n"
                                  "0.7 -7 1 0 8.5 9 255 128 1 7\n"
                                  "0 1 3 0.25 0.5 0.75\n"
                                  "1 2 0\n"
                                  "1 3 0 1 2 6 0 0 1 0 1 1\n"
                                  "0 3 2 1 0 0\n"
                                  "5 0 1 2 1 0\n");
  ExpectExtrasMesh(ReadPly(WriteFile("extras.ply", text)));
}

TEST_F(PlyReadTest, SkipsExtraPropertiesAndElementsBinary) {
  Bytes bytes(StrCat("ply\nformat binary_little_endian 1.0\n", kExtrasHeader));
  // camera
  bytes.Put(0.5f).Put(uint8_t{2}).Put(0.1f).Put(0.2f);
  bytes.Put(1.5f).Put(uint8_t{0});
  // vertex: confidence x neighbours y z red green blue alpha
  bytes.Put(0.9f).Put(1.0).Put(uint8_t{3}).Put(1).Put(2).Put(2).Put(2.0).Put(3.0);
  bytes.Put(uint8_t{10}).Put(uint8_t{20}).Put(uint8_t{30}).Put(uint8_t{255});
  bytes.Put(0.8f).Put(4.0).Put(uint8_t{0}).Put(5.0).Put(6.0);
  bytes.Put(uint8_t{0}).Put(uint8_t{0}).Put(uint8_t{0}).Put(uint8_t{0});
  bytes.Put(0.7f).Put(-7.0).Put(uint8_t{1}).Put(0).Put(8.5).Put(9.0);
  bytes.Put(uint8_t{255}).Put(uint8_t{128}).Put(uint8_t{1}).Put(uint8_t{7});
  // edge
  bytes.Put(0).Put(1).Put(uint8_t{3}).Put(0.25).Put(0.5).Put(0.75);
  bytes.Put(1).Put(2).Put(uint8_t{0});
  // face: flags vertex_indices texcoord
  bytes.Put(uint8_t{1}).Put(uint8_t{3}).Put(0).Put(1).Put(2);
  bytes.Put(uint8_t{6}).Put(0.0f).Put(0.0f).Put(1.0f).Put(0.0f).Put(1.0f).Put(1.0f);
  bytes.Put(uint8_t{0}).Put(uint8_t{3}).Put(2).Put(1).Put(0).Put(uint8_t{0});
  // tristrips
  bytes.Put(5).Put(0).Put(1).Put(2).Put(1).Put(0);
  ExpectExtrasMesh(ReadPly(WriteFile("extras.ply", bytes.str())));
}

TEST_F(PlyReadTest, VertexIndexWithIntCount) {
  Bytes bytes(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\n"
      "property uchar x\nproperty uchar y\nproperty uchar z\n"
      "element face 2\nproperty list int int vertex_index\nend_header\n");
  for (uint8_t i = 0; i < 4; ++i) bytes.Put(i).Put(uint8_t(2 * i)).Put(uint8_t(3 * i));
  bytes.Put(3).Put(0).Put(1).Put(2);
  bytes.Put(4).Put(3).Put(2).Put(1).Put(0);
  const TriangleMesh mesh = ReadPly(WriteFile("vertex_index.ply", bytes.str()));
  EXPECT_EQ(mesh.vertices[3], Eigen::Vector3d(3, 6, 9));
  EXPECT_EQ(mesh.faces, (std::vector<Face>{{0, 1, 2}, {3, 2, 1}, {3, 1, 0}}));
}

TEST_F(PlyReadTest, PointCloudWithoutFaces) {
  const fs::path path = WriteFile("cloud.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 2\n"
                                  "property float x\nproperty float y\nproperty float z\n"
                                  "property float nx\nproperty float ny\nproperty float nz\n"
                                  "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                                  "end_header\n"
                                  "1 2 3 0 0 1 255 0 0\n"
                                  "-1 -2 -3 1 0 0 0 255 0\n");
  const TriangleMesh mesh = ReadPly(path);
  EXPECT_EQ(mesh.vertices, (std::vector<Eigen::Vector3d>{{1, 2, 3}, {-1, -2, -3}}));
  EXPECT_EQ(mesh.normals, (std::vector<Eigen::Vector3d>{{0, 0, 1}, {1, 0, 0}}));
  EXPECT_EQ(mesh.colors, (std::vector<std::array<uint8_t, 3>>{{255, 0, 0}, {0, 255, 0}}));
  EXPECT_TRUE(mesh.faces.empty());
}

TEST_F(PlyReadTest, CommentsObjInfoAndCrlfHeader) {
  Bytes bytes(
      "ply\r\nformat binary_little_endian 1.0\r\ncomment made by hand\r\n"
      "obj_info num_cols 2\r\n\r\nelement   vertex 3\r\ncomment between\r\n"
      "property\tdouble x\r\nproperty double y\r\nproperty double z\r\n"
      "element face 1\r\nproperty list uchar uint vertex_indices\r\nend_header\r\n");
  bytes.Put(0.0).Put(0.0).Put(0.0).Put(1.0).Put(0.0).Put(0.0).Put(0.0).Put(1.0).Put(0.0);
  bytes.Put(uint8_t{3}).Put(0u).Put(1u).Put(2u);
  const TriangleMesh mesh = ReadPly(WriteFile("crlf.ply", bytes.str()));
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(mesh.faces, (std::vector<Face>{{0, 1, 2}}));
}

TEST_F(PlyReadTest, FacesBeforeVertices) {
  const fs::path path = WriteFile("faces_first.ply",
                                  "ply\nformat ascii 1.0\n"
                                  "element face 1\nproperty list uchar uint vertex_indices\n"
                                  "element vertex 3\n"
                                  "property float x\nproperty float y\nproperty float z\n"
                                  "end_header\n"
                                  "3 2 1 0\n0 0 0\n1 0 0\n0 1 0\n");
  const TriangleMesh mesh = ReadPly(path);
  EXPECT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.faces, (std::vector<Face>{{2, 1, 0}}));
}

TEST_F(PlyReadTest, ColorConversions) {
  // uchar with alpha (ignored), float 0..1 (scaled, rounded, clamped), ushort (clamped).
  const fs::path path = WriteFile("colors.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 3\n"
                                  "property float x\nproperty float y\nproperty float z\n"
                                  "property float red\nproperty float green\n"
                                  "property float blue\nproperty uchar alpha\n"
                                  "end_header\n"
                                  "0 0 0 0 0.5 1 12\n"
                                  "0 0 0 -1 2 0.2 255\n"
                                  "0 0 0 nan 0.999 0.001 0\n");
  EXPECT_EQ(ReadPly(path).colors,
            (std::vector<std::array<uint8_t, 3>>{{0, 128, 255}, {0, 255, 51}, {0, 255, 0}}));

  const fs::path ushort_path = WriteFile("ushort_colors.ply",
                                         "ply\nformat ascii 1.0\nelement vertex 1\n"
                                         "property float x\nproperty float y\nproperty float z\n"
                                         "property ushort red\nproperty ushort green\n"
                                         "property ushort blue\nend_header\n"
                                         "0 0 0 65535 7 256\n");
  EXPECT_EQ(ReadPly(ushort_path).colors, (std::vector<std::array<uint8_t, 3>>{{255, 7, 255}}));
}

TEST_F(PlyReadTest, EveryScalarTypeNameForPositions) {
  const std::string_view names[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                    "float", "double", "int8",    "uint8",  "int16", "uint16",
                                    "int32", "uint32", "float32", "float64"};
  for (const std::string_view name : names) {
    SCOPED_TRACE(name);
    Bytes bytes(StrCat("ply\nformat binary_little_endian 1.0\nelement vertex 1\n", "property ",
                       name, " x\nproperty ", name, " y\nproperty ", name, " z\nend_header\n"));
    for (const int value : {1, 100, 127}) {
      const std::string_view n = name;
      if (n == "char" || n == "int8") bytes.Put(int8_t(value));
      if (n == "uchar" || n == "uint8") bytes.Put(uint8_t(value));
      if (n == "short" || n == "int16") bytes.Put(int16_t(value));
      if (n == "ushort" || n == "uint16") bytes.Put(uint16_t(value));
      if (n == "int" || n == "int32") bytes.Put(int32_t(value));
      if (n == "uint" || n == "uint32") bytes.Put(uint32_t(value));
      if (n == "float" || n == "float32") bytes.Put(float(value));
      if (n == "double" || n == "float64") bytes.Put(double(value));
    }
    const TriangleMesh mesh = ReadPly(WriteFile("types.ply", bytes.str()));
    EXPECT_EQ(mesh.vertices, (std::vector<Eigen::Vector3d>{{1, 100, 127}}));

    const std::string ascii =
        StrCat("ply\nformat ascii 1.0\nelement vertex 1\n", "property ", name, " x\nproperty ",
               name, " y\nproperty ", name, " z\nend_header\n+1 100 127\n");
    EXPECT_EQ(ReadPly(WriteFile("types.ply", ascii)).vertices,
              (std::vector<Eigen::Vector3d>{{1, 100, 127}}));
  }
}

// ---------------------------------------------------------------------------------
// Errors.

using PlyReadErrorTest = TempDirTest;

// An ASCII triangle file whose header is `header_middle` between format and end.
std::string AsciiPly(std::string_view header_middle, std::string_view body) {
  return StrCat("ply\nformat ascii 1.0\n", header_middle, "end_header\n", body);
}

constexpr std::string_view kXyz = "property float x\nproperty float y\nproperty float z\n";

TEST_F(PlyReadErrorTest, MissingFileOrDirectory) {
  ExpectReadError(dir_.path() / "absent.ply", "does not exist");
  fs::create_directory(dir_.path() / "folder.ply");
  ExpectReadError(dir_.path() / "folder.ply", "not a regular file");
}

TEST_F(PlyReadErrorTest, NotAPlyFile) {
  ExpectReadError(WriteFile("empty.ply", ""), "not a PLY file");
  ExpectReadError(WriteFile("text.ply", "hello world\n"), "not a PLY file");
  ExpectReadError(WriteFile("plywood.ply", "plywood\nformat ascii 1.0\n"), "not a PLY file");
  ExpectReadError(WriteFile("jpeg.ply", std::string("\xff\xd8\xff\xe0\0\x10JFIF", 10)),
                  "not a PLY file");
}

TEST_F(PlyReadErrorTest, UnsupportedFormatOrVersion) {
  ExpectReadError(WriteFile("middle.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"),
                  "unsupported format 'binary_middle_endian'");
  ExpectReadError(WriteFile("v2.ply", "ply\nformat ascii 2.0\nend_header\n"),
                  "unsupported PLY version");
}

TEST_F(PlyReadErrorTest, MalformedHeader) {
  ExpectReadError(WriteFile("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 0\n"),
                  "end_header");
  ExpectReadError(WriteFile("no_format.ply", "ply\nend_header\n"), "no format");
  ExpectReadError(WriteFile("type.ply", AsciiPly("element vertex 0\nproperty half x\n", "")),
                  "unknown property type 'half'");
  ExpectReadError(
      WriteFile("count_type.ply",
                AsciiPly("element face 0\nproperty list float int vertex_indices\n", "")),
      "count type");
  ExpectReadError(WriteFile("keyword.ply", AsciiPly("element vertex 0\nproprety float x\n", "")),
                  "unknown header keyword");
  ExpectReadError(WriteFile("orphan.ply", AsciiPly("property float x\n", "")),
                  "before any element");
  ExpectReadError(WriteFile("negative.ply", AsciiPly("element vertex -1\n", "")), "invalid count");
  ExpectReadError(WriteFile("huge.ply", AsciiPly("element vertex 99999999999999999999\n", "")),
                  "invalid count");
  ExpectReadError(WriteFile("twice.ply",
                            AsciiPly(StrCat("element vertex 0\n", kXyz, "property float x\n"), "")),
                  "second property 'x'");
  ExpectReadError(WriteFile("no_vertex.ply", AsciiPly("element point 0\n", "")),
                  "no vertex element");
}

TEST_F(PlyReadErrorTest, VertexElementWithoutXyz) {
  ExpectReadError(WriteFile("no_z.ply", AsciiPly("element vertex 1\nproperty float x\n"
                                                 "property float y\n",
                                                 "1 2\n")),
                  "vertex element has no x/y/z");
  ExpectReadError(
      WriteFile("partial_normal.ply",
                AsciiPly(StrCat("element vertex 1\n", kXyz, "property float nx\n"), "1 2 3 0\n")),
      "only some of nx/ny/nz");
  ExpectReadError(WriteFile("list_x.ply", AsciiPly("element vertex 1\nproperty list uchar float x\n"
                                                   "property float y\nproperty float z\n",
                                                   "1 1 2 3\n")),
                  "is a list");
}

TEST_F(PlyReadErrorTest, IndexOutOfRange) {
  std::string body;
  for (int i = 0; i < 8; ++i) body += "0 0 0\n";
  const std::string header = StrCat("element vertex 8\n", kXyz,
                                    "element face 13\nproperty list uchar int vertex_indices\n");
  std::string faces;
  for (int i = 0; i < 12; ++i) faces += "3 0 1 2\n";
  ExpectReadError(WriteFile("index.ply", AsciiPly(header, body + faces + "3 0 99 2\n")),
                  "face 12: vertex index 99 out of range (8 vertices)");
  ExpectReadError(WriteFile("negative_index.ply", AsciiPly(header, body + faces + "3 0 -1 2\n")),
                  "vertex index -1 out of range (8 vertices)");
  ExpectReadError(WriteFile("two.ply", AsciiPly(header, body + faces + "2 0 1\n")),
                  "need at least 3");
  ExpectReadError(
      WriteFile("float_index.ply",
                AsciiPly(StrCat("element vertex 1\n", kXyz,
                                "element face 1\nproperty list uchar float vertex_indices\n"),
                         "0 0 0\n3 0 0 0\n")),
      "integer index type");
}

TEST_F(PlyReadErrorTest, TruncatedFaceElement) {
  const std::string header = StrCat("element vertex 3\n", kXyz,
                                    "element face 6\nproperty list uchar int vertex_indices\n");
  std::string body = "0 0 0\n1 0 0\n0 1 0\n";
  for (int i = 0; i < 5; ++i) body += "3 0 1 2\n";
  ExpectReadError(WriteFile("cut.ply", AsciiPly(header, body + "3 0 1")),
                  "file truncated in element 'face' at item 5");

  // Binary: the sixth face loses its last index. (The first face is a quad, so the
  // bytes left still pass the up-front check of 6 triangles' worth.)
  Bytes bytes(StrCat("ply\nformat binary_little_endian 1.0\n", header, "end_header\n"));
  for (int i = 0; i < 3; ++i) bytes.Put(float(i)).Put(0.0f).Put(float(i == 2));
  bytes.Put(uint8_t{4}).Put(0).Put(1).Put(2).Put(0);
  for (int i = 1; i < 6; ++i) bytes.Put(uint8_t{3}).Put(0).Put(1).Put(2);
  const std::string whole = bytes.str();
  ExpectReadError(WriteFile("cut_binary.ply", whole.substr(0, whole.size() - 4)),
                  "in element 'face' at item 5");
  ExpectReadError(WriteFile("cut_binary.ply", whole.substr(0, whole.size() - 4)), "truncated");
  // ... or the whole element is missing.
  ExpectReadError(WriteFile("no_faces.ply", whole.substr(0, whole.size() - (17 + 5 * 13))),
                  "file truncated in element 'face'");
}

TEST_F(PlyReadErrorTest, HeaderClaimsMoreItemsThanTheFileHolds) {
  // Must fail on the size check, not attempt a multi-terabyte allocation.
  Bytes bytes(StrCat("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n", kXyz,
                     "end_header\n"));
  bytes.Put(1.0f).Put(2.0f).Put(3.0f);
  ExpectReadError(WriteFile("greedy.ply", bytes.str()), "file truncated in element 'vertex'");

  Bytes faces(StrCat("ply\nformat binary_little_endian 1.0\nelement vertex 3\n", kXyz,
                     "element face 18446744073709551615\n",
                     "property list uchar int vertex_indices\nend_header\n"));
  for (int i = 0; i < 9; ++i) faces.Put(0.0f);
  faces.Put(uint8_t{3}).Put(0).Put(1).Put(2);
  ExpectReadError(WriteFile("greedy_faces.ply", faces.str()), "file truncated in element 'face'");

  ExpectReadError(WriteFile("greedy_ascii.ply",
                            AsciiPly(StrCat("element vertex 4000000000\n", kXyz), "1 2 3\n")),
                  "file truncated in element 'vertex'");
}

TEST_F(PlyReadErrorTest, ListCountTooLarge) {
  Bytes bytes(StrCat("ply\nformat binary_little_endian 1.0\nelement vertex 3\n", kXyz,
                     "element face 1\nproperty list int int vertex_indices\nend_header\n"));
  for (int i = 0; i < 9; ++i) bytes.Put(0.0f);
  bytes.Put(1000000000).Put(0).Put(1).Put(2);
  ExpectReadError(WriteFile("long_list.ply", bytes.str()), "list count 1000000000 too large");

  // Also in an element that is only skipped.
  Bytes skipped(StrCat("ply\nformat binary_little_endian 1.0\n",
                       "element strip 1\nproperty list uint uint vertex_indices\n",
                       "element vertex 1\n", kXyz, "end_header\n"));
  skipped.Put(4000000000u).Put(0.0f).Put(0.0f).Put(0.0f);
  ExpectReadError(WriteFile("long_skipped_list.ply", skipped.str()),
                  "list count 4000000000 too large");

  Bytes negative(StrCat("ply\nformat binary_little_endian 1.0\nelement vertex 3\n", kXyz,
                        "element face 1\nproperty list int int vertex_indices\nend_header\n"));
  for (int i = 0; i < 9; ++i) negative.Put(0.0f);
  negative.Put(-3).Put(0).Put(1).Put(2);
  ExpectReadError(WriteFile("negative_list.ply", negative.str()), "negative list count -3");
}

TEST_F(PlyReadErrorTest, NonFiniteVertexCoordinate) {
  const std::string header = StrCat("element vertex 5\n", kXyz);
  ExpectReadError(WriteFile("nan.ply", AsciiPly(header, "0 0 0\n1 1 1\n2 2 2\n3 nan 3\n4 4 4\n")),
                  "non-finite vertex coordinate at vertex 3");
  ExpectReadError(
      WriteFile("overflow.ply", AsciiPly(header, "0 0 0\n1 1 1\n2 2 2\n3 3 1e39\n4 4 4\n")),
      "non-finite vertex coordinate at vertex 3");

  Bytes bytes(StrCat("ply\nformat binary_little_endian 1.0\n", header, "end_header\n"));
  for (int i = 0; i < 5; ++i) {
    bytes.Put(float(i)).Put(i == 3 ? std::numeric_limits<float>::infinity() : 0.0f).Put(0.0f);
  }
  ExpectReadError(WriteFile("inf.ply", bytes.str()), "non-finite vertex coordinate at vertex 3");

  ExpectReadError(
      WriteFile("nan_normal.ply", AsciiPly(StrCat("element vertex 1\n", kXyz, "property float nx\n",
                                                  "property float ny\nproperty float nz\n"),
                                           "0 0 0 nan 0 1\n")),
      "non-finite normal at vertex 0");
}

// poisson_mesher's output: a NaN vertex among good ones is left out, with its faces,
// when the caller asks for that; the rest renumbered in order.
TEST_F(PlyReadErrorTest, NonFiniteVerticesCanBeDroppedWithTheirFaces) {
  const std::string header = StrCat("element vertex 5\n", kXyz, "element face 3\nproperty list uchar int vertex_indices\n");
  const fs::path file =
      WriteFile("nan_faces.ply", AsciiPly(header, "0 0 0\n1 0 0\n0 1 0\nnan 0 0\n1 1 0\n3 0 1 2\n3 1 3 4\n3 1 4 2\n"));
  ExpectReadError(file, "non-finite vertex coordinate at vertex 3");
  size_t dropped = 0;
  const TriangleMesh mesh = ReadPly(file, {.drop_non_finite = true}, &dropped);
  EXPECT_EQ(dropped, 1u);
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.vertices[3], Eigen::Vector3d(1, 1, 0)) << "vertex 4 becomes 3";
  ASSERT_EQ(mesh.faces.size(), 2u) << "the face through vertex 3 goes";
  EXPECT_EQ(mesh.faces[0], (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(mesh.faces[1], (std::array<uint32_t, 3>{1, 3, 2}));
  size_t none = 7;
  ReadPly(WriteFile("fine.ply", AsciiPly(StrCat("element vertex 1\n", kXyz), "0 0 0\n")), {.drop_non_finite = true}, &none);
  EXPECT_EQ(none, 0u);
}

TEST_F(PlyReadErrorTest, InvalidAsciiValues) {
  const std::string header = StrCat("element vertex 2\n", kXyz, "property uchar red\n",
                                    "property uchar green\nproperty uchar blue\n");
  ExpectReadError(WriteFile("word.ply", AsciiPly(header, "0 0 0 1 2 3\n1 abc 1 1 2 3\n")),
                  "invalid float value 'abc' in element 'vertex' at item 1");
  ExpectReadError(WriteFile("range.ply", AsciiPly(header, "0 0 0 1 2 3\n1 1 1 1 256 3\n")),
                  "value 256 out of range for uchar");
  ExpectReadError(WriteFile("fraction.ply", AsciiPly(header, "0 0 0 1 2 3\n1 1 1 1 2.5 3\n")),
                  "invalid uchar value '2.5'");
  ExpectReadError(WriteFile("long.ply", AsciiPly(header, std::string(1000, '7'))), "invalid float");
}

// Whatever the damage, ReadPly returns or throws ulr::Error; any other exception or a
// crash fails the test.
TEST_F(PlyReadErrorTest, NeverFailsOtherwiseOnDamagedFiles) {
  TriangleMesh mesh = AwkwardMesh(true, true);
  const fs::path binary_path = dir_.path() / "good.ply";
  const fs::path ascii_path = dir_.path() / "good_ascii.ply";
  WritePly(binary_path, mesh, PlyFormat::kBinaryLittleEndian);
  WritePly(ascii_path, mesh, PlyFormat::kAscii);
  const std::string binary = ReadText(binary_path);
  const std::string ascii = ReadText(ascii_path);
  // Plus a file exercising skipped elements and lists.
  const std::string extras = StrCat("ply\nformat ascii 1.0\n", kExtrasHeader,
                                    "0.5 2 0.1 0.2\n1.5 0\n0.9 1 3 1 2 2 2 3 10 20 30 255\n"
                                    "0.8 4 0 5 6 0 0 0 0\n0.7 -7 1 0 8.5 9 255 128 1 7\n"
                                    "0 1 3 0.25 0.5 0.75\n1 2 0\n1 3 0 1 2 6 0 0 1 0 1 1\n"
                                    "0 3 2 1 0 0\n5 0 1 2 1 0\n");

  const fs::path damaged = dir_.path() / "damaged.ply";
  auto read_damaged = [&](const std::string& bytes) {
    WriteFile("damaged.ply", bytes);
    try {
      ReadPly(damaged);
      return true;
    } catch (const Error&) {
      return false;
    }
  };

  // Every binary prefix is missing data, so every one must be refused.
  for (size_t length = 0; length < binary.size(); ++length) {
    EXPECT_FALSE(read_damaged(binary.substr(0, length))) << length;
  }
  for (const std::string* text : {&ascii, &extras}) {
    for (size_t length = 0; length < text->size(); ++length) read_damaged(text->substr(0, length));
  }

  std::mt19937 random(12345);
  for (const std::string* original : {&binary, &ascii, &extras}) {
    for (int trial = 0; trial < 1500; ++trial) {
      std::string bytes = *original;
      const int flips = 1 + static_cast<int>(random() % 4);
      for (int k = 0; k < flips; ++k) {
        bytes[random() % bytes.size()] = static_cast<char>(random() % 256);
      }
      read_damaged(bytes);
    }
  }
}

}  // namespace
}  // namespace ulr
