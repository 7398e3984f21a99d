// Semi-regular test hierarchies: named base meshes, refined uniformly or
// adaptively (random faces, with the restriction closure), canonicalized,
// with odd vertices displaced from their parent edge's midpoint.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "mesh/semi_regular_mesh.h"
#include "nmc/generate.h"
#include "wavelet/stencil.h"

namespace nmc::test {

class TestRng {  // SplitMix64
 public:
  explicit TestRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double symmetric() { return 2.0 * uniform() - 1.0; }

 private:
  std::uint64_t state_;
};

// A bipyramid over an n-gon: apexes of valence n, equator vertices of valence 4.
inline TriangleMesh make_bipyramid(int n) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    double a = 2 * std::numbers::pi * i / n;
    m.positions.push_back({std::cos(a), std::sin(a), 0.0});
  }
  m.positions.push_back({0, 0, 1});
  m.positions.push_back({0, 0, -1});
  auto top = static_cast<std::uint32_t>(n), bottom = static_cast<std::uint32_t>(n + 1);
  for (int i = 0; i < n; ++i) {
    auto a = static_cast<std::uint32_t>(i), b = static_cast<std::uint32_t>((i + 1) % n);
    m.triangles.push_back({a, b, top});
    m.triangles.push_back({b, a, bottom});
  }
  return m;
}

// A cube as 12 triangles (valences 4 and 5).
inline TriangleMesh make_cube() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// A base with vertices of valence 3 to 12: the two apexes of bipyramids
// over 3..12-gons are glued... kept simple: a disjoint union of bipyramids
// (several components, which the hierarchy must support too).
inline TriangleMesh make_valence_zoo() {
  TriangleMesh zoo;
  for (int n = 3; n <= 12; ++n) {
    TriangleMesh b = make_bipyramid(n);
    auto offset = static_cast<std::uint32_t>(zoo.positions.size());
    for (Vec3d p : b.positions) zoo.positions.push_back(p + Vec3d{3.0 * n, 0, 0});
    for (Triangle t : b.triangles) zoo.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return zoo;
}

struct BaseFamily {
  std::string name;
  TriangleMesh base;
};

inline std::vector<BaseFamily> base_families() {
  MoleculeOptions coarse;
  coarse.resolution = 8;  // a coarse molecule (genus 1) stands in for a decimated one
  TriangleMesh molecule = generate_molecule(coarse).value();
  return {{"icosahedron", make_icosahedron()},
          {"torus", make_torus(8, 4)},
          {"cube", make_cube()},
          {"grid", make_plane_grid(3)},
          {"cylinder", make_open_cylinder(6, 2)},
          {"valence3to12", make_valence_zoo()},
          {"molecule", molecule}};
}

// Refines `levels` levels: every face (uniform) or each face with
// probability `fraction` (adaptive), then canonicalizes.
inline SemiRegularMesh refine(const TriangleMesh& base, int levels, double fraction, std::uint64_t seed) {
  SemiRegularMesh mesh = SemiRegularMesh::from_base(base).value();
  TestRng rng(seed);
  for (int level = 0; level < levels; ++level) {
    const auto n = static_cast<std::uint32_t>(mesh.num_faces(level));
    bool any = false;
    for (std::uint32_t f = 0; f < n; ++f)
      if (fraction >= 1.0 || rng.uniform() < fraction) {
        mesh.split(level, f);
        any = true;
      }
    if (!any && n > 0) mesh.split(level, 0);  // keep the requested depth
  }
  mesh.canonicalize();
  return mesh;
}

// Positions: base as given; each odd vertex at its parent edge's midpoint
// plus a random offset of `amplitude` × the edge length (deterministic).
inline std::vector<Vec3d> displaced_positions(const SemiRegularMesh& mesh, const TriangleMesh& base, double amplitude,
                                              std::uint64_t seed) {
  std::vector<Vec3d> p(base.positions.begin(), base.positions.end());
  p.resize(mesh.num_vertices());
  TestRng rng(seed);
  for (std::uint32_t v = static_cast<std::uint32_t>(mesh.num_base_vertices()); v < mesh.num_vertices(); ++v) {
    EdgeRef e = mesh.parent_edge(v);
    const Triangle& t = mesh.corners(mesh.birth_level(v) - 1, e.face);
    Vec3d a = p[t[e.k]], b = p[t[(e.k + 1) % 3]];
    double len = norm(b - a);
    p[v] = 0.5 * (a + b) + amplitude * len * Vec3d{rng.symmetric(), rng.symmetric(), rng.symmetric()};
  }
  return p;
}

// A normal mesh of the unit sphere: the icosahedron refined `levels` levels
// (every face with probability `fraction`), each odd vertex the hit of the
// line through its Butterfly prediction along its frame normal with the
// sphere (solved exactly: |s + t n| = 1, the root nearest 0).
struct SphereHierarchy {
  SemiRegularMesh mesh;
  std::vector<Vec3d> positions;
};
// Pierces the odd vertices of ids >= first_vertex again, in id order (coarse
// to fine), from the positions of the others.
inline void pierce_sphere_from(const SemiRegularMesh& mesh, std::vector<Vec3d>& positions, std::uint32_t first_vertex) {
  Stencil scratch;
  for (std::uint32_t v = std::max(first_vertex, static_cast<std::uint32_t>(mesh.num_base_vertices()));
       v < mesh.num_vertices(); ++v) {
    const int level = mesh.birth_level(v) - 1;
    const EdgeRef e = mesh.parent_edge(v);
    const Vec3d s = butterfly_predict(mesh, level, e, positions, scratch);
    const Vec3d n = local_frame(mesh, level, e, positions).n;
    const double b = dot(s, n), root = std::sqrt(b * b - squared_norm(s) + 1.0);
    const double t = std::abs(-b + root) < std::abs(-b - root) ? -b + root : -b - root;
    positions[v] = s + t * n;
  }
}
inline SphereHierarchy pierced_sphere(int levels, double fraction) {
  const TriangleMesh base = make_icosahedron();
  SphereHierarchy h{refine(base, levels, fraction, 7), {}};
  h.positions.assign(base.positions.begin(), base.positions.end());
  h.positions.resize(h.mesh.num_vertices());
  pierce_sphere_from(h.mesh, h.positions, 0);
  return h;
}

}  // namespace nmc::test
