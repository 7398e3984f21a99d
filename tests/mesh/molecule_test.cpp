// The embedded default mesh: closed, manifold, genus >= 1, 10K-30K vertices,
// irregular, deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "nmc/generate.h"
#include "nmc/mesh.h"

namespace nmc {
namespace {

// Smallest angle of a triangle, in degrees.
double min_angle_deg(const TriangleMesh& m, const Triangle& t) {
  double best = 180;
  for (int k = 0; k < 3; ++k) {
    Vec3d p = m.positions[t[k]], q = m.positions[t[(k + 1) % 3]], r = m.positions[t[(k + 2) % 3]];
    Vec3d u = q - p, v = r - p;
    double c = dot(u, v) / (norm(u) * norm(v));
    best = std::min(best, std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI);
  }
  return best;
}

TEST(Molecule, DefaultIsAClosedManifoldWithHandles) {
  Result<TriangleMesh> mesh = generate_molecule();
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  MeshInfo info = compute_mesh_info(*mesh);
  EXPECT_GE(info.referenced_vertices, 10000u);
  EXPECT_LE(info.referenced_vertices, 30000u);
  EXPECT_EQ(info.vertices, info.referenced_vertices);
  EXPECT_EQ(info.components, 1u);
  EXPECT_EQ(info.boundary_loops, 0u);
  EXPECT_EQ(info.non_manifold_edges, 0u);
  EXPECT_EQ(info.non_manifold_vertices, 0u);
  EXPECT_EQ(info.degenerate_faces, 0u);
  EXPECT_EQ(info.zero_area_faces, 0u);
  EXPECT_EQ(info.duplicate_faces, 0u);
  EXPECT_GE(info.genus, 1);
  EXPECT_TRUE(info.consistently_oriented);
  EXPECT_GT(info.signed_volume, 0.0);  // outward
  // Irregular, sliver-prone like real iso-surfaces: a good share of
  // triangles with a smallest angle under 10 degrees.
  std::size_t slivers = 0;
  for (const Triangle& t : mesh->triangles)
    if (min_angle_deg(*mesh, t) < 10.0) ++slivers;
  EXPECT_GT(static_cast<double>(slivers) / static_cast<double>(info.faces), 0.05);
}

TEST(Molecule, SeedsAndResolutionsKeepTheTopologyValid) {
  for (std::uint64_t seed : {2u, 3u, 17u}) {
    MoleculeOptions options;
    options.seed = seed;
    options.resolution = 48;
    Result<TriangleMesh> mesh = generate_molecule(options);
    ASSERT_TRUE(mesh.ok());
    MeshInfo info = compute_mesh_info(*mesh);
    EXPECT_GE(info.genus, 1) << "seed " << seed;
    EXPECT_EQ(info.boundary_loops, 0u) << "seed " << seed;
    EXPECT_EQ(info.non_manifold_vertices + info.non_manifold_edges, 0u) << "seed " << seed;
    EXPECT_TRUE(info.consistently_oriented) << "seed " << seed;
  }
}

TEST(Molecule, Deterministic) {
  Result<TriangleMesh> a = generate_molecule(), b = generate_molecule();
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->positions.size(), b->positions.size());
  EXPECT_TRUE(a->positions == b->positions);
  EXPECT_TRUE(a->triangles == b->triangles);
  MoleculeOptions other;
  other.seed = 2;
  Result<TriangleMesh> c = generate_molecule(other);
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(c->positions == a->positions);
}

TEST(Molecule, RejectsBadResolution) {
  MoleculeOptions options;
  options.resolution = 4;
  EXPECT_EQ(generate_molecule(options).status().code(), StatusCode::InvalidArgument);
  options.resolution = 5000;
  EXPECT_EQ(generate_molecule(options).status().code(), StatusCode::InvalidArgument);
}

}  // namespace
}  // namespace nmc
