// Boundary edges (see boundary_edges.h).
#include "mesh/boundary_edges.h"

#include <algorithm>
#include <utility>

#include "mesh/edge_key.h"

namespace nmc {

std::vector<EdgeSide> sorted_edge_sides(std::span<const Triangle> triangles) {
  std::vector<EdgeSide> sides;
  sides.reserve(3 * triangles.size());
  for (std::uint32_t t = 0; t < triangles.size(); ++t)
    for (std::uint32_t k = 0; k < 3; ++k)
      sides.push_back({undirected_edge_key(triangles[t][k], triangles[t][k == 2 ? 0 : k + 1]), 3 * t + k});
  std::sort(sides.begin(), sides.end());
  return sides;
}

std::vector<std::uint8_t> boundary_edge_mask(std::span<const EdgeSide> sides, std::size_t num_triangles) {
  std::vector<std::uint8_t> mask(num_triangles, 0);
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].first == sides[i].first) ++j;
    if (j - i == 1) mask[sides[i].second / 3] |= static_cast<std::uint8_t>(1u << (sides[i].second % 3));
    i = j;
  }
  return mask;
}

std::vector<std::uint8_t> boundary_edge_mask(std::span<const Triangle> triangles) {
  return boundary_edge_mask(sorted_edge_sides(triangles), triangles.size());
}

EdgeCensus edge_census(std::span<const Triangle> triangles, std::size_t num_vertices) {
  const std::vector<EdgeSide> sides = sorted_edge_sides(triangles);
  EdgeCensus census;
  census.boundary_edges_at.assign(num_vertices, 0);
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].first == sides[i].first) ++j;
    ++census.edges;
    if (j - i == 1) {
      ++census.boundary_edges_at[sides[i].first >> 32];
      ++census.boundary_edges_at[sides[i].first & 0xffffffffu];
    }
    i = j;
  }
  return census;
}

}  // namespace nmc
