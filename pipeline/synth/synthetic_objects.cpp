#include "pipeline/synth/synthetic_objects.h"

#include <cmath>
#include <numbers>

#include "io/core/error.h"

namespace ulr {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// A uniform Catmull-Rom spline through `points`, sampled `per_span` times per span.
std::vector<Vector2d> CatmullRom(const std::vector<Vector2d>& points, int per_span) {
  std::vector<Vector2d> out;
  const int n = static_cast<int>(points.size());
  for (int i = 0; i + 1 < n; ++i) {
    const Vector2d& p0 = points[std::max(i - 1, 0)];
    const Vector2d& p1 = points[i];
    const Vector2d& p2 = points[i + 1];
    const Vector2d& p3 = points[std::min(i + 2, n - 1)];
    for (int s = 0; s < per_span; ++s) {
      const double t = static_cast<double>(s) / per_span;
      const double t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                           (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3));
    }
  }
  out.push_back(points.back());
  return out;
}

// Revolves a profile (r, z) about the z axis. The first and last profile points must
// lie on the axis (r = 0): the surface is then closed.
void AddLathe(const std::vector<Vector2d>& profile, int segments, TriangleMesh& mesh) {
  // A profile point on the axis is one vertex (a pole), so the surface is closed there
  // in its topology too, not only in its shape.
  const int rows = static_cast<int>(profile.size());
  std::vector<uint32_t> row_start(static_cast<size_t>(rows));
  std::vector<bool> on_axis(static_cast<size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    row_start[r] = static_cast<uint32_t>(mesh.vertices.size());
    on_axis[r] = profile[r].x() < 1e-12;
    for (int s = 0; s < (on_axis[r] ? 1 : segments); ++s) {
      const double phi = 2.0 * kPi * s / segments;
      mesh.vertices.emplace_back(profile[r].x() * std::cos(phi), profile[r].x() * std::sin(phi),
                                 profile[r].y());
    }
  }
  const auto index = [&](int r, int s) {
    return row_start[r] + (on_axis[r] ? 0u : static_cast<uint32_t>(s % segments));
  };
  for (int r = 0; r + 1 < rows; ++r) {
    for (int s = 0; s < segments; ++s) {
      // Outward (counter-clockwise from outside) when the profile runs bottom to top
      // on the outside; the triangles that would collapse onto a pole are skipped.
      if (!on_axis[r]) mesh.faces.push_back({index(r, s), index(r, s + 1), index(r + 1, s + 1)});
      if (!on_axis[r + 1]) mesh.faces.push_back({index(r, s), index(r + 1, s + 1), index(r + 1, s)});
    }
  }
}

// A tube of radius `radius` along a cubic Bezier curve, capped at both ends.
void AddTube(const std::array<Vector3d, 4>& control, double radius, int along, int around,
             TriangleMesh& mesh) {
  const auto point = [&](double t) {
    const double u = 1.0 - t;
    return (u * u * u) * control[0] + (3 * u * u * t) * control[1] + (3 * u * t * t) * control[2] +
           (t * t * t) * control[3];
  };
  const auto tangent = [&](double t) {
    const double u = 1.0 - t;
    return ((3 * u * u) * (control[1] - control[0]) + (6 * u * t) * (control[2] - control[1]) +
            (3 * t * t) * (control[3] - control[2]))
        .normalized();
  };
  const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
  Vector3d reference = Vector3d::UnitY();  // the curve lies in the x-z plane
  for (int i = 0; i <= along; ++i) {
    const double t = static_cast<double>(i) / along;
    const Vector3d c = point(t), d = tangent(t);
    const Vector3d a = (reference - reference.dot(d) * d).normalized();
    const Vector3d b = d.cross(a);
    for (int j = 0; j < around; ++j) {
      const double phi = 2.0 * kPi * j / around;
      mesh.vertices.push_back(c + radius * (std::cos(phi) * a + std::sin(phi) * b));
    }
  }
  const auto index = [&](int i, int j) {
    return base + static_cast<uint32_t>(i * around + (j % around));
  };
  for (int i = 0; i < along; ++i) {
    for (int j = 0; j < around; ++j) {
      mesh.faces.push_back({index(i, j), index(i, j + 1), index(i + 1, j + 1)});
      mesh.faces.push_back({index(i, j), index(i + 1, j + 1), index(i + 1, j)});
    }
  }
  // Caps (buried in the body, but they keep the tube closed).
  for (int end = 0; end < 2; ++end) {
    const int ring = end == 0 ? 0 : along;
    const uint32_t centre = static_cast<uint32_t>(mesh.vertices.size());
    mesh.vertices.push_back(point(end == 0 ? 0.0 : 1.0));
    for (int j = 0; j < around; ++j) {
      if (end == 0) {
        mesh.faces.push_back({centre, index(ring, j + 1), index(ring, j)});
      } else {
        mesh.faces.push_back({centre, index(ring, j), index(ring, j + 1)});
      }
    }
  }
}

// Revolves a closed profile loop (r, z), none of it on the axis, about the z axis: a
// ring-shaped solid such as a shell's wall. Oriented like AddLathe's: outward when the
// loop runs up the outside.
void AddRing(const std::vector<Vector2d>& loop, int segments, TriangleMesh& mesh) {
  const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
  const int rows = static_cast<int>(loop.size());
  for (const Vector2d& p : loop) {
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * kPi * s / segments;
      mesh.vertices.emplace_back(p.x() * std::cos(phi), p.x() * std::sin(phi), p.y());
    }
  }
  const auto index = [&](int r, int s) {
    return base + static_cast<uint32_t>((r % rows) * segments + s % segments);
  };
  for (int r = 0; r < rows; ++r) {
    for (int s = 0; s < segments; ++s) {
      mesh.faces.push_back({index(r, s), index(r, s + 1), index(r + 1, s + 1)});
      mesh.faces.push_back({index(r, s), index(r + 1, s + 1), index(r + 1, s)});
    }
  }
}

}  // namespace

TriangleMesh MakeJug() {
  // Profile from the bottom centre, out along the foot, up the outside, over the lip
  // and down into the mouth to its floor: (r, z).
  const std::vector<Vector2d> control = {
      {0.00, 0.00}, {0.30, 0.00}, {0.46, 0.03}, {0.62, 0.25}, {0.76, 0.62}, {0.70, 1.00},
      {0.52, 1.25}, {0.32, 1.45}, {0.30, 1.62}, {0.44, 1.84}, {0.47, 1.90}, {0.41, 1.90},
      {0.26, 1.72}, {0.18, 1.58}, {0.00, 1.52}};
  TriangleMesh mesh;
  AddLathe(CatmullRom(control, 10), 144, mesh);
  // The handle leaves the shoulder and rejoins the belly, standing off the body.
  AddTube({Vector3d(0.50, 0.0, 1.28), Vector3d(1.30, 0.0, 1.50), Vector3d(1.35, 0.0, 0.30),
           Vector3d(0.70, 0.0, 0.50)},
          0.075, 96, 24, mesh);
  mesh.normals = VertexNormals(mesh);
  return mesh;
}

// The bowl stands this high on its stand.
constexpr double kBowlStandHeight = 0.6;

TriangleMesh MakeBowl() {
  // One closed profile: out along the underside, up the outer wall, round the lip and
  // down the inner wall, 3-5% of the radius from the outer one, to the floor: (r, z).
  const std::vector<Vector2d> control = {
      {0.00, 0.00}, {0.25, 0.00}, {0.45, 0.06}, {0.70, 0.22},  {0.88, 0.45},  {0.98, 0.70}, {1.01, 0.75},
      {0.985, 0.77}, {0.955, 0.71}, {0.85, 0.48}, {0.675, 0.255}, {0.44, 0.10}, {0.24, 0.05}, {0.00, 0.05}};
  TriangleMesh mesh;
  AddLathe(CatmullRom(control, 10), 160, mesh);
  for (Vector3d& v : mesh.vertices) {
    // A rim that rises and falls three times, like a draped cloth's hem; inner and outer
    // walls move together, so the shell keeps its thickness.
    const double r = std::hypot(v.x(), v.y()), phi = std::atan2(v.y(), v.x());
    v.z() += kBowlStandHeight + 0.12 * std::sin(3.0 * phi) * std::pow(r, 4.0);
  }
  mesh.normals = VertexNormals(mesh);
  return mesh;
}

TriangleMesh MakeCollar() {
  // The outer wall from the hem up to the neck: (r, z).
  const std::vector<Vector2d> control = {{1.00, 0.00}, {0.985, 0.18}, {0.92, 0.38}, {0.80, 0.55},
                                         {0.64, 0.68}, {0.50, 0.76},  {0.42, 0.83}, {0.40, 0.90}};
  const std::vector<Vector2d> outer = CatmullRom(control, 12);
  constexpr double kThickness = 0.035;
  // The inner wall: the outer one moved inwards along its normal, walked back down; the
  // loop closes across the neck's lip and the hem's.
  std::vector<Vector2d> loop = outer;
  for (size_t i = outer.size(); i-- > 0;) {
    const Vector2d tangent = (outer[std::min(i + 1, outer.size() - 1)] - outer[i == 0 ? 0 : i - 1]).normalized();
    const Vector2d inward(-tangent.y(), tangent.x());  // left of the upward tangent: towards the axis
    loop.push_back(outer[i] + kThickness * inward);
  }
  TriangleMesh mesh;
  AddRing(loop, 160, mesh);
  for (Vector3d& v : mesh.vertices) {
    const double r = std::hypot(v.x(), v.y()), phi = std::atan2(v.y(), v.x());
    v.z() += kBowlStandHeight + 0.02 + 0.06 * std::sin(3.0 * phi) * std::pow(r, 4.0);
  }
  mesh.normals = VertexNormals(mesh);
  return mesh;
}

TriangleMesh MakeBowlStand() {
  // A pedestal: a wide foot, a slim column up to the bowl's underside.
  const double h = kBowlStandHeight;
  const std::vector<Vector2d> profile = {{0.00, 0.00}, {0.55, 0.00}, {0.55, 0.06}, {0.20, 0.09},
                                         {0.11, 0.20}, {0.11, h - 0.08}, {0.20, h}, {0.00, h}};
  TriangleMesh mesh;
  AddLathe(profile, 64, mesh);
  mesh.normals = VertexNormals(mesh);
  return mesh;
}

TriangleMesh MakeStone() {
  constexpr int kRings = 96, kSegments = 160;
  TriangleMesh mesh;
  const auto surface = [](double theta, double phi) {
    // A squashed, lumpy sphere with vertical grooves and a hollow pressed into the top.
    double r = 1.0 + 0.07 * std::sin(3.0 * phi + 0.4) * std::sin(2.0 * theta) +
               0.05 * std::cos(5.0 * theta + phi) - 0.04 * std::pow(std::cos(9.0 * phi), 8.0);
    Vector3d p(0.85 * r * std::sin(theta) * std::cos(phi), 0.70 * r * std::sin(theta) * std::sin(phi),
               0.95 * r * std::cos(theta));
    const double hollow = std::exp(-std::pow(theta / 0.45, 2.0));
    p.z() -= 0.45 * hollow;
    p.z() += 0.95;  // stand on z = 0 (roughly)
    return p;
  };
  for (int r = 0; r <= kRings; ++r) {
    const double theta = kPi * r / kRings;
    for (int s = 0; s < kSegments; ++s) {
      mesh.vertices.push_back(surface(theta, 2.0 * kPi * s / kSegments));
    }
  }
  const auto index = [](int r, int s) { return static_cast<uint32_t>(r * kSegments + s % kSegments); };
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      // Skip the triangles that would collapse onto a pole.
      if (r + 1 < kRings) mesh.faces.push_back({index(r, s), index(r + 1, s), index(r + 1, s + 1)});
      if (r > 0) mesh.faces.push_back({index(r, s), index(r + 1, s + 1), index(r, s + 1)});
    }
  }
  mesh.normals = VertexNormals(mesh);
  return mesh;
}

std::vector<std::string> SyntheticObjectNames() { return {"jug", "stone", "bowl", "collar"}; }

TriangleMesh MakeSyntheticObject(const std::string& name) {
  if (name == "jug") return MakeJug();
  if (name == "stone") return MakeStone();
  if (name == "bowl") return MakeBowl();
  if (name == "collar") return MakeCollar();
  throw Error(StrCat("unknown synthetic object '", name, "' (choose jug, stone, bowl or collar)"));
}

TriangleMesh MakeSyntheticSupport(const std::string& name) {
  return name == "bowl" || name == "collar" ? MakeBowlStand() : TriangleMesh{};
}

}  // namespace ulr
