// nmc/mesh.h — the plain triangle mesh every stage reads and writes, and its
// topological summary.
//
// A TriangleMesh is an indexed face set: positions and triangles of indices
// into them. Nothing else is stored (no normals, no attributes). It may hold
// unreferenced vertices (bunny.off has 1,113): they are not surface, and every
// algorithm ignores them. The invariant every reader guarantees: each index is
// < positions.size() and every coordinate is finite.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace nmc {

// A 3-vector of doubles; the few operations the stages need.
struct Vec3d {
  double x = 0, y = 0, z = 0;

  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  friend constexpr Vec3d operator+(Vec3d a, Vec3d b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend constexpr Vec3d operator-(Vec3d a, Vec3d b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend constexpr Vec3d operator-(Vec3d a) { return {-a.x, -a.y, -a.z}; }
  friend constexpr Vec3d operator*(double s, Vec3d a) { return {s * a.x, s * a.y, s * a.z}; }
  friend constexpr Vec3d operator*(Vec3d a, double s) { return {s * a.x, s * a.y, s * a.z}; }
  friend constexpr Vec3d operator/(Vec3d a, double s) { return {a.x / s, a.y / s, a.z / s}; }
  constexpr Vec3d& operator+=(Vec3d b) {
    x += b.x;
    y += b.y;
    z += b.z;
    return *this;
  }
  constexpr Vec3d& operator-=(Vec3d b) {
    x -= b.x;
    y -= b.y;
    z -= b.z;
    return *this;
  }
  constexpr Vec3d& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend constexpr bool operator==(Vec3d a, Vec3d b) = default;
};

constexpr double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3d cross(Vec3d a, Vec3d b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double squared_norm(Vec3d a) { return dot(a, a); }
inline double norm(Vec3d a) { return std::sqrt(dot(a, a)); }

using Triangle = std::array<std::uint32_t, 3>;

struct TriangleMesh {
  std::vector<Vec3d> positions;
  std::vector<Triangle> triangles;
};

// Axis-aligned bounding box; empty() when min > max.
struct BoundingBox {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3d min{kInf, kInf, kInf};
  Vec3d max{-kInf, -kInf, -kInf};
  bool empty() const { return min.x > max.x; }
  double diagonal() const { return empty() ? 0.0 : norm(max - min); }
};

// Bounding box of the vertices that some triangle uses (unreferenced
// vertices are not surface and do not count).
BoundingBox referenced_bounding_box(const TriangleMesh& mesh);

// Number of distinct vertices used by the triangles.
std::size_t count_referenced_vertices(const TriangleMesh& mesh);

// Topological and geometric summary, as `nmc info` prints it. Definitions
// (they follow ../shared/data/meshes/MANIFEST.md):
// - components: groups of faces joined through shared vertices;
// - boundary_loops: connected components (through shared vertices) of the
//   edges that have exactly one face;
// - non_manifold_edges: edges with more than two faces;
// - non_manifold_vertices: vertices whose incident faces form more than one
//   fan (connected through the manifold edges around the vertex);
// - degenerate_faces: faces that repeat a vertex index (not a triangle
//   topologically; the MANIFEST's definition);
// - zero_area_faces: faces with distinct indices whose corners are collinear
//   or coincide in exact arithmetic of the stored coordinates (ogre.off has 4);
// - duplicate_faces: faces with the same vertex set as an earlier face;
// - euler_characteristic = referenced_vertices − edges + faces, and
//   genus = (2·components − χ − boundary_loops) / 2 (summed over components);
// - consistently_oriented: every edge with two faces is used once in each
//   direction, and no edge has more than two faces;
// - signed_volume: Σ det(a, b, c) / 6 over faces; negative means inside-out
//   (meaningful only for closed, oriented meshes).
struct MeshInfo {
  std::size_t vertices = 0;
  std::size_t referenced_vertices = 0;
  std::size_t faces = 0;
  std::size_t edges = 0;
  std::size_t components = 0;
  std::size_t boundary_loops = 0;
  std::size_t boundary_edges = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t non_manifold_vertices = 0;
  std::size_t degenerate_faces = 0;
  std::size_t zero_area_faces = 0;
  std::size_t duplicate_faces = 0;
  long long euler_characteristic = 0;
  long long genus = 0;
  BoundingBox bbox;
  double bbox_diag = 0;
  bool consistently_oriented = true;
  double signed_volume = 0;
  double surface_area = 0;
};

MeshInfo compute_mesh_info(const TriangleMesh& mesh);

}  // namespace nmc
