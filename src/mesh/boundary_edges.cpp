// Boundary edges (see boundary_edges.h).
#include "mesh/boundary_edges.h"

#include <algorithm>
#include <utility>

#include "mesh/edge_key.h"

namespace nmc {

std::vector<std::uint8_t> boundary_edge_mask(std::span<const Triangle> triangles) {
  // (undirected edge key, 3 * triangle + k), sorted: equal keys are adjacent.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edges;
  edges.reserve(3 * triangles.size());
  for (std::uint32_t t = 0; t < triangles.size(); ++t)
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint64_t a = triangles[t][k], b = triangles[t][k == 2 ? 0 : k + 1];
      edges.push_back({std::min(a, b) << 32 | std::max(a, b), 3 * t + k});
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::uint8_t> mask(triangles.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 1) mask[edges[i].second / 3] |= static_cast<std::uint8_t>(1u << (edges[i].second % 3));
    i = j;
  }
  return mask;
}

EdgeCensus edge_census(std::span<const Triangle> triangles, std::size_t num_vertices) {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * triangles.size());
  for (const Triangle& t : triangles)
    for (std::size_t k = 0; k < 3; ++k) keys.push_back(undirected_edge_key(t[k], t[k == 2 ? 0 : k + 1]));
  std::sort(keys.begin(), keys.end());
  EdgeCensus census;
  census.boundary_edges_at.assign(num_vertices, 0);
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    ++census.edges;
    if (j - i == 1) {
      ++census.boundary_edges_at[keys[i] >> 32];
      ++census.boundary_edges_at[keys[i] & 0xffffffffu];
    }
    i = j;
  }
  return census;
}

}  // namespace nmc
