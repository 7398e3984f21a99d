// Boundary edges of a triangle soup: an undirected edge used by exactly one
// triangle.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "nmc/mesh.h"

namespace nmc {

// Every side of every triangle as (undirected edge key, 3 · triangle + k),
// side k running from corner k to corner k+1, sorted: the sides of one edge
// are adjacent, in triangle order (two for an interior edge of a manifold,
// one on the boundary). Deterministic (a sort, no hashing).
using EdgeSide = std::pair<std::uint64_t, std::uint32_t>;
std::vector<EdgeSide> sorted_edge_sides(std::span<const Triangle> triangles);

// Per triangle, bit k set when its edge k (corner k to corner k+1) is a
// boundary edge; from the triangles, or from their sorted_edge_sides().
std::vector<std::uint8_t> boundary_edge_mask(std::span<const Triangle> triangles);
std::vector<std::uint8_t> boundary_edge_mask(std::span<const EdgeSide> sides, std::size_t num_triangles);

// The edges of a triangle soup over vertices [0, num_vertices): how many
// distinct undirected edges, and per vertex how many boundary edges end
// there. With V the vertices the triangles use, V − edges + triangles is the
// Euler characteristic (1 for a disk), and a boundary without pinches has 2
// boundary edges at each of its vertices. \pre every index < num_vertices.
struct EdgeCensus {
  std::size_t edges = 0;
  std::vector<int> boundary_edges_at;
};
EdgeCensus edge_census(std::span<const Triangle> triangles, std::size_t num_vertices);

}  // namespace nmc
