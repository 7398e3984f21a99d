// nmc/generate.h — meshes we own: the embedded default mesh ("molecule") and
// the simple named shapes the tests use. All are deterministic.
#pragma once

#include <cstdint>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc {

// The default mesh: the iso-surface {f = 1} of f(p) = Σ_i exp(−|p − c_i|²/r_i²)
// over Gaussian blobs arranged as a ring of atoms (so the surface has genus
// ≥ 1) with side groups placed by `seed`, extracted on a `resolution`³ grid
// by marching cubes with each cube split into six tetrahedra (Freudenthal
// split along the main diagonal), which resolves the ambiguous cube cases
// consistently and yields a closed 2-manifold. Like real iso-surfaces, the
// result has many irregular and sliver triangles. The default resolution
// gives about 20K vertices. Outward-oriented.
struct MoleculeOptions {
  std::uint64_t seed = 1;
  int resolution = 64;  // grid cells along the longest side; [8, 1024]
  Status validate() const;
};
Result<TriangleMesh> generate_molecule(const MoleculeOptions& options = {});

// Named shapes (outward-oriented where closed).
TriangleMesh make_icosahedron(double radius = 1.0);
TriangleMesh make_icosphere(int subdivisions, double radius = 1.0);  // 10·4^n + 2 vertices
TriangleMesh make_torus(int major_segments, int minor_segments, double major_radius = 1.0, double minor_radius = 0.35);
// An open n×n-quad grid on z = 0 in [0, size]², two triangles per quad.
TriangleMesh make_plane_grid(int n, double size = 1.0);
// A cylinder with its two ends open (two boundary loops).
TriangleMesh make_open_cylinder(int segments, int rings, double radius = 1.0, double height = 2.0);
// Two disjoint icospheres: two components.
TriangleMesh make_two_spheres(int subdivisions);

}  // namespace nmc
