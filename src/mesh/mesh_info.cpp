// Topological summary of an indexed triangle mesh (see nmc/mesh.h for the
// definitions, which follow ../shared/data/meshes/MANIFEST.md).
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "mesh/edge_key.h"
#include "nmc/mesh.h"

namespace nmc {
namespace {

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Per undirected edge: how many faces use it, and how many use it a→b with
// a < b (the rest use it b→a).
struct EdgeUse {
  std::uint32_t faces = 0;
  std::uint32_t forward = 0;
};

}  // namespace

BoundingBox referenced_bounding_box(const TriangleMesh& mesh) {
  BoundingBox box;
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t v : t) {
      const Vec3d& p = mesh.positions[v];
      for (int k = 0; k < 3; ++k) {
        box.min[k] = std::min(box.min[k], p[k]);
        box.max[k] = std::max(box.max[k], p[k]);
      }
    }
  return box;
}

std::size_t count_referenced_vertices(const TriangleMesh& mesh) {
  std::vector<bool> used(mesh.positions.size(), false);
  std::size_t count = 0;
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t v : t)
      if (!used[v]) {
        used[v] = true;
        ++count;
      }
  return count;
}

MeshInfo compute_mesh_info(const TriangleMesh& mesh) {
  MeshInfo info;
  const std::size_t num_vertices = mesh.positions.size();
  info.vertices = num_vertices;
  info.faces = mesh.triangles.size();
  info.referenced_vertices = count_referenced_vertices(mesh);
  info.bbox = referenced_bounding_box(mesh);
  info.bbox_diag = info.bbox.diagonal();

  // Edges, degenerate faces, volume and area.
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(mesh.triangles.size() * 2);
  double volume6 = 0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3d &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    volume6 += dot(a, cross(b, c));
    Vec3d n = cross(b - a, c - a);
    info.surface_area += 0.5 * norm(n);
    bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (repeated) {
      ++info.degenerate_faces;
    } else if (n.x == 0 && n.y == 0 && n.z == 0) {
      ++info.zero_area_faces;
    }
    for (int k = 0; k < 3; ++k) {
      std::uint32_t u = t[k], v = t[(k + 1) % 3];
      if (u == v) continue;  // a repeated index is not an edge
      EdgeUse& use = edges[undirected_edge_key(u, v)];
      ++use.faces;
      if (u < v) ++use.forward;
    }
  }
  info.signed_volume = volume6 / 6.0;
  info.edges = edges.size();

  // Duplicate faces: same vertex set as an earlier face.
  {
    std::vector<Triangle> sorted(mesh.triangles);
    for (Triangle& t : sorted) std::sort(t.begin(), t.end());
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i] == sorted[i - 1]) ++info.duplicate_faces;
  }

  // Components: faces joined through shared vertices.
  DisjointSets vertex_sets(num_vertices);
  for (const Triangle& t : mesh.triangles) {
    vertex_sets.unite(t[0], t[1]);
    vertex_sets.unite(t[1], t[2]);
  }
  {
    std::vector<bool> seen(num_vertices, false);
    for (const Triangle& t : mesh.triangles) {
      std::uint32_t root = vertex_sets.find(t[0]);
      if (!seen[root]) {
        seen[root] = true;
        ++info.components;
      }
    }
  }

  // Boundary loops (components of boundary edges), manifold edges, orientation.
  DisjointSets boundary_sets(num_vertices);
  std::vector<bool> on_boundary(num_vertices, false);
  for (const auto& [key, use] : edges) {
    auto u = static_cast<std::uint32_t>(key >> 32), v = static_cast<std::uint32_t>(key & 0xffffffffu);
    if (use.faces == 1) {
      ++info.boundary_edges;
      boundary_sets.unite(u, v);
      on_boundary[u] = on_boundary[v] = true;
    } else if (use.faces > 2) {
      ++info.non_manifold_edges;
      info.consistently_oriented = false;
    } else if (use.forward != 1) {
      info.consistently_oriented = false;  // both faces traverse it the same way
    }
  }
  for (std::size_t v = 0; v < num_vertices; ++v)
    if (on_boundary[v] && boundary_sets.find(static_cast<std::uint32_t>(v)) == v) ++info.boundary_loops;

  // Non-manifold vertices: incident faces split into more than one fan, where
  // two faces around v are joined when they share a manifold edge at v.
  {
    // Corners grouped by vertex (CSR).
    std::vector<std::uint32_t> offset(num_vertices + 1, 0);
    for (const Triangle& t : mesh.triangles)
      for (std::uint32_t v : t) ++offset[v + 1];
    std::partial_sum(offset.begin(), offset.end(), offset.begin());
    std::vector<std::uint32_t> corner_face(offset.back());
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      for (std::uint32_t v : mesh.triangles[f]) corner_face[fill[v]++] = static_cast<std::uint32_t>(f);

    std::vector<std::uint32_t> local_parent;
    std::unordered_map<std::uint32_t, std::uint32_t> first_face_by_neighbour;
    for (std::size_t v = 0; v < num_vertices; ++v) {
      std::uint32_t begin = offset[v], end = offset[v + 1];
      if (end - begin < 2) continue;
      std::uint32_t n = end - begin;
      local_parent.resize(n);
      std::iota(local_parent.begin(), local_parent.end(), 0u);
      auto find = [&](std::uint32_t x) {
        while (local_parent[x] != x) x = local_parent[x] = local_parent[local_parent[x]];
        return x;
      };
      first_face_by_neighbour.clear();
      for (std::uint32_t i = 0; i < n; ++i) {
        const Triangle& t = mesh.triangles[corner_face[begin + i]];
        for (std::uint32_t w : t) {
          if (w == v) continue;
          auto it = edges.find(undirected_edge_key(static_cast<std::uint32_t>(v), w));
          if (it == edges.end() || it->second.faces != 2) continue;  // only manifold edges join
          auto [pos, inserted] = first_face_by_neighbour.emplace(w, i);
          if (!inserted) {
            std::uint32_t a = find(pos->second), b = find(i);
            if (a != b) local_parent[std::max(a, b)] = std::min(a, b);
          }
        }
      }
      std::uint32_t fans = 0;
      for (std::uint32_t i = 0; i < n; ++i)
        if (find(i) == i) ++fans;
      if (fans > 1) ++info.non_manifold_vertices;
    }
  }

  info.euler_characteristic = static_cast<long long>(info.referenced_vertices) - static_cast<long long>(info.edges) +
                              static_cast<long long>(info.faces);
  info.genus = (2 * static_cast<long long>(info.components) - info.euler_characteristic -
                static_cast<long long>(info.boundary_loops)) /
               2;
  return info;
}

}  // namespace nmc
