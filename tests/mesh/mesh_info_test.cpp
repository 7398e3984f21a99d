// compute_mesh_info on shapes with hand-computed topology.
#include <gtest/gtest.h>

#include <cmath>

#include "nmc/generate.h"
#include "nmc/mesh.h"

namespace nmc {
namespace {

TEST(MeshInfo, SingleTriangle) {
  TriangleMesh mesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  MeshInfo info = compute_mesh_info(mesh);
  EXPECT_EQ(info.referenced_vertices, 3u);
  EXPECT_EQ(info.edges, 3u);
  EXPECT_EQ(info.components, 1u);
  EXPECT_EQ(info.boundary_loops, 1u);
  EXPECT_EQ(info.boundary_edges, 3u);
  EXPECT_EQ(info.euler_characteristic, 1);
  EXPECT_EQ(info.genus, 0);
  EXPECT_DOUBLE_EQ(info.surface_area, 0.5);  // exact in binary
  EXPECT_DOUBLE_EQ(info.bbox_diag, std::sqrt(2.0));
}

TEST(MeshInfo, IcosahedronIsClosedGenusZeroOutward) {
  MeshInfo info = compute_mesh_info(make_icosahedron());
  EXPECT_EQ(info.referenced_vertices, 12u);
  EXPECT_EQ(info.faces, 20u);
  EXPECT_EQ(info.edges, 30u);
  EXPECT_EQ(info.boundary_loops, 0u);
  EXPECT_EQ(info.genus, 0);
  EXPECT_TRUE(info.consistently_oriented);
  EXPECT_GT(info.signed_volume, 0.0);
  // Volume of the unit-circumradius icosahedron: (5/12)(3+√5)a³ with a = 4/√(10+2√5).
  double a = 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
  EXPECT_NEAR(info.signed_volume, 5.0 / 12.0 * (3.0 + std::sqrt(5.0)) * a * a * a, 1e-12);
}

TEST(MeshInfo, IcosphereCounts) {
  for (int n = 0; n <= 4; ++n) {
    MeshInfo info = compute_mesh_info(make_icosphere(n));
    std::size_t faces = 20u << (2 * n);
    EXPECT_EQ(info.faces, faces) << "n = " << n;
    EXPECT_EQ(info.referenced_vertices, faces / 2 + 2) << "n = " << n;
    EXPECT_EQ(info.genus, 0);
    EXPECT_TRUE(info.consistently_oriented);
  }
}

TEST(MeshInfo, TorusHasGenusOne) {
  MeshInfo info = compute_mesh_info(make_torus(24, 12));
  EXPECT_EQ(info.referenced_vertices, 24u * 12u);
  EXPECT_EQ(info.euler_characteristic, 0);
  EXPECT_EQ(info.genus, 1);
  EXPECT_EQ(info.boundary_loops, 0u);
  EXPECT_TRUE(info.consistently_oriented);
  EXPECT_GT(info.signed_volume, 0.0);
  // Volume of the torus 2π²Rr² (R = 1, r = 0.35). The inscribed 24×12
  // polyhedron is smaller by about sinc(2π/24)·sinc(2π/12)·... ≈ 5.6%; 7% bounds it.
  double exact = 2 * M_PI * M_PI * 1.0 * 0.35 * 0.35;
  EXPECT_LT(info.signed_volume, exact);
  EXPECT_NEAR(info.signed_volume, exact, 0.07 * exact);
}

TEST(MeshInfo, OpenCylinderHasTwoBoundaryLoops) {
  MeshInfo info = compute_mesh_info(make_open_cylinder(16, 5));
  EXPECT_EQ(info.boundary_loops, 2u);
  EXPECT_EQ(info.boundary_edges, 32u);
  EXPECT_EQ(info.genus, 0);
  EXPECT_EQ(info.euler_characteristic, 0);
  EXPECT_EQ(info.components, 1u);
}

TEST(MeshInfo, PlaneGridIsADisk) {
  MeshInfo info = compute_mesh_info(make_plane_grid(6));
  EXPECT_EQ(info.referenced_vertices, 49u);
  EXPECT_EQ(info.faces, 72u);
  EXPECT_EQ(info.boundary_loops, 1u);
  EXPECT_EQ(info.boundary_edges, 24u);
  EXPECT_EQ(info.euler_characteristic, 1);
  EXPECT_EQ(info.genus, 0);
  EXPECT_NEAR(info.surface_area, 1.0, 1e-12);  // 72 rounded half-cross products
}

TEST(MeshInfo, TwoComponents) {
  MeshInfo info = compute_mesh_info(make_two_spheres(2));
  EXPECT_EQ(info.components, 2u);
  EXPECT_EQ(info.euler_characteristic, 4);
  EXPECT_EQ(info.genus, 0);
}

TEST(MeshInfo, BowTieVertexIsNonManifold) {
  // Two triangles sharing only vertex 0.
  TriangleMesh mesh{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}};
  MeshInfo info = compute_mesh_info(mesh);
  EXPECT_EQ(info.non_manifold_vertices, 1u);
  EXPECT_EQ(info.non_manifold_edges, 0u);
  EXPECT_EQ(info.components, 1u);  // joined through the shared vertex
  EXPECT_EQ(info.boundary_loops, 1u);
}

TEST(MeshInfo, NonManifoldEdgeDegenerateAndDuplicateFaces) {
  TriangleMesh mesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {2, 0, 0}},
                    {{0, 1, 2},
                     {1, 0, 3},
                     {0, 1, 4},    // edge 0-1 has three faces
                     {2, 1, 0},    // duplicate of face 0 (other orientation)
                     {0, 1, 5},    // collinear: zero area
                     {2, 2, 3}}};  // repeated index
  MeshInfo info = compute_mesh_info(mesh);
  EXPECT_EQ(info.non_manifold_edges, 1u);
  EXPECT_EQ(info.duplicate_faces, 1u);
  EXPECT_EQ(info.degenerate_faces, 1u);  // the repeated index
  EXPECT_EQ(info.zero_area_faces, 1u);   // the collinear one
  EXPECT_FALSE(info.consistently_oriented);
}

TEST(MeshInfo, FlippedFaceBreaksOrientation) {
  TriangleMesh mesh = make_icosahedron();
  std::swap(mesh.triangles[3][0], mesh.triangles[3][1]);
  EXPECT_FALSE(compute_mesh_info(mesh).consistently_oriented);
}

TEST(MeshInfo, UnreferencedVerticesDoNotCount) {
  TriangleMesh mesh = make_icosahedron();
  mesh.positions.push_back({100, 100, 100});
  MeshInfo info = compute_mesh_info(mesh);
  EXPECT_EQ(info.vertices, 13u);
  EXPECT_EQ(info.referenced_vertices, 12u);
  EXPECT_DOUBLE_EQ(info.bbox_diag, compute_mesh_info(make_icosahedron()).bbox_diag);
}

}  // namespace
}  // namespace nmc
