// Boundary edges (see boundary_edges.h).
#include "mesh/boundary_edges.h"

#include <algorithm>
#include <utility>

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

}  // namespace nmc
