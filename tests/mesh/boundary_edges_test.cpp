// boundary_edge_mask and edge_census on the smallest cases, counted by hand.
#include "mesh/boundary_edges.h"

#include <gtest/gtest.h>

#include <vector>

namespace nmc {
namespace {

TEST(EdgeCensus, SingleTriangleIsADiskWithThreeBoundaryEdges) {
  const std::vector<Triangle> t = {{0, 1, 2}};
  const EdgeCensus c = edge_census(t, 3);
  EXPECT_EQ(c.edges, 3u);
  EXPECT_EQ(c.boundary_edges_at, (std::vector<int>{2, 2, 2}));
  EXPECT_EQ(boundary_edge_mask(t), (std::vector<std::uint8_t>{0b111}));
}

TEST(EdgeCensus, QuadSharesItsDiagonal) {
  // Two triangles over the diagonal (0, 2): 5 edges, V − E + F = 4 − 5 + 2 = 1.
  const std::vector<Triangle> t = {{0, 1, 2}, {0, 2, 3}};
  const EdgeCensus c = edge_census(t, 4);
  EXPECT_EQ(c.edges, 5u);
  EXPECT_EQ(c.boundary_edges_at, (std::vector<int>{2, 2, 2, 2}));
  // Edge k runs from corner k to k+1: the diagonal is edge 2 of the first
  // triangle (2 -> 0) and edge 0 of the second (0 -> 2).
  EXPECT_EQ(boundary_edge_mask(t), (std::vector<std::uint8_t>{0b011, 0b110}));
}

TEST(EdgeCensus, TetrahedronIsClosed) {
  const std::vector<Triangle> t = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  const EdgeCensus c = edge_census(t, 5);  // vertex 4 unused
  EXPECT_EQ(c.edges, 6u);                  // 4 − 6 + 4 = 2: a sphere
  EXPECT_EQ(c.boundary_edges_at, (std::vector<int>{0, 0, 0, 0, 0}));
  EXPECT_EQ(boundary_edge_mask(t), (std::vector<std::uint8_t>{0, 0, 0, 0}));
}

TEST(EdgeCensus, BowtiePinchHasFourBoundaryEdges) {
  // Two triangles meeting at vertex 2 only: 5 − 6 + 2 = 1, like a disk, but
  // the pinch shows as 4 boundary edges at one vertex (the region check
  // wants 2 at each).
  const std::vector<Triangle> t = {{0, 1, 2}, {2, 3, 4}};
  const EdgeCensus c = edge_census(t, 5);
  EXPECT_EQ(c.edges, 6u);
  EXPECT_EQ(c.boundary_edges_at, (std::vector<int>{2, 2, 4, 2, 2}));
}

}  // namespace
}  // namespace nmc
