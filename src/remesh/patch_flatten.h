// A small disk of the input surface, mapped one to one onto the plane: the
// domain in which the untangling re-embeds a tangled region of the remesh
// (untangle.h, 4).
//
// This work is based on: Tutte, "How to draw a graph" (1963) — with its
// boundary fixed on a convex polygon, each interior vertex of a triangulated
// disk at the mean of its neighbours gives an embedding without fold; and
// Floater, "Mean value coordinates" (2003) — positive weights from a 3D
// triangulation's angles, with the same guarantee; Lévy, Petitjean, Ray,
// Maillot, "Least squares conformal maps for automatic texture atlas
// generation" (2002) — the conformal map with a free boundary. Tutte's map
// is used twice: for the input patch where its conformal map is not one to
// one (mean value weights, boundary on a circle) and for the remesh region
// (uniform weights, boundary where its vertices fall in the patch's plane).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mesh/semi_regular_mesh.h"  // kNoIndex
#include "nmc/mesh.h"

namespace nmc {

struct PlanePoint {
  double u = 0, v = 0;
};

// The triangles across each triangle's edges: across[t][k] is across the
// edge from corner k to corner k + 1, kNoIndex where the edge is on the
// boundary or has more than two faces.
std::vector<std::array<std::uint32_t, 3>> triangle_neighbours(const TriangleMesh& mesh);

class InputPatch {
 public:
  // The seed triangles grown by `layers` layers of triangles across edges,
  // with any hole filled (up to kFillRounds rounds), mapped onto the plane:
  // by the least squares conformal map (two boundary vertices pinned at
  // their distance) where that is one to one, which keeps a developable
  // patch isometric up to scale (a plane meeting a wall at a crease); else onto the unit
  // disk, the boundary by arc length onto the circle and the interior by
  // Floater's mean value weights (closer to conformal than uniform ones,
  // which pinched the untangling's regions in the plane). The disk map
  // squeezed fandisk's walls, and the regions re-embedded there pulled
  // their vertices off them. nullopt if the grown set is not one
  // topological disk, or exceeds max_triangles.
  static constexpr int kFillRounds = 6;
  static std::optional<InputPatch> grow(const TriangleMesh& input,
                                        const std::vector<std::array<std::uint32_t, 3>>& neighbours,
                                        std::span<const std::uint32_t> seeds, int layers, std::size_t max_triangles);

  // The plane point of p, a point of input triangle t (by its barycentric
  // coordinates there), or nullopt if t is not in the patch or degenerate.
  std::optional<PlanePoint> to_plane(std::uint32_t t, Vec3d p) const;
  // The surface point at plane point q: the patch triangle containing q
  // (within a relative tolerance), at q's barycentric coordinates there;
  // nullopt outside the patch.
  std::optional<Vec3d> to_surface(PlanePoint q) const;

  std::size_t num_triangles() const { return triangles_.size(); }

 private:
  const TriangleMesh* input_ = nullptr;
  std::vector<std::uint32_t> triangles_;  // input triangle ids, sorted
  std::vector<std::uint32_t> vertices_;   // input vertex ids, sorted
  std::vector<PlanePoint> plane_;         // per entry of vertices_
  PlanePoint plane_of(std::uint32_t input_vertex) const;
};

// Tutte's embedding of a triangulated disk in the plane: `fixed` gives the
// plane points of the vertices that do not move (every boundary vertex), the
// others go to the mean of their neighbours. `triangles` index [0, n);
// fixed[i] nullopt for a free vertex. Returns the plane points of all n, or
// nullopt if the system cannot be solved (a free vertex with no path to a
// fixed one).
// With `positions` (one per vertex), Floater's mean value weights from
// them instead of uniform ones (a map closer to conformal).
std::optional<std::vector<PlanePoint>> tutte_embedding(std::size_t n, std::span<const Triangle> triangles,
                                                       std::span<const std::optional<PlanePoint>> fixed,
                                                       std::span<const Vec3d> positions = {});

// Twice the signed area of the plane triangle abc (positive: counter-clockwise).
inline double orient2(PlanePoint a, PlanePoint b, PlanePoint c) {
  return (b.u - a.u) * (c.v - a.v) - (b.v - a.v) * (c.u - a.u);
}

}  // namespace nmc
