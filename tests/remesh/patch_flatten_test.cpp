// The input patch's flattening and Tutte's embedding
// (src/remesh/patch_flatten.h), against values worked out by hand.
#include "remesh/patch_flatten.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

namespace nmc {
namespace {

// A regular n-gon of radius 1 around a centre vertex (index n): n
// triangles (centre, i, i + 1), counter-clockwise seen from +z.
TriangleMesh fan(int n, double z_centre = 0) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / n;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  m.positions.push_back({0, 0, z_centre});
  const auto c = static_cast<std::uint32_t>(n);
  for (std::uint32_t i = 0; i < c; ++i) m.triangles.push_back({c, i, (i + 1) % c});
  return m;
}

// A w x h grid of unit squares in z = 0, two triangles each,
// counter-clockwise seen from +z; vertex (i, j) is j * (w + 1) + i.
TriangleMesh grid(int w, int h) {
  TriangleMesh m;
  for (int j = 0; j <= h; ++j)
    for (int i = 0; i <= w; ++i) m.positions.push_back({double(i), double(j), 0});
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (w + 1) + i); };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Uniform weights: the free centre goes to the mean of its fixed ring; a
// square's corners (±1, 0), (0, ±1) shifted by (2, 3) put it at (2, 3).
TEST(TutteEmbedding, UniformCentreIsTheMeanOfItsRing) {
  const TriangleMesh m = fan(4);
  std::vector<std::optional<PlanePoint>> fixed = {PlanePoint{3, 3}, PlanePoint{2, 4}, PlanePoint{1, 3},
                                                  PlanePoint{2, 2}, std::nullopt};
  // Move one corner: the mean moves by a quarter of it.
  fixed[0] = PlanePoint{4, 3};
  const auto plane = tutte_embedding(5, m.triangles, fixed);
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR((*plane)[4].u, 9.0 / 4, 1e-12);
  EXPECT_NEAR((*plane)[4].v, 3.0, 1e-12);
}

// Mean value weights tan(a/2)/r, by hand: the centre at the origin, its
// ring (1, 0, 0), (0, 1, 0), (-1, 0, 0), (0, -2, 0). Every angle at the
// centre is 90 degrees (tan 45° = 1), so ring vertex i gets 1/r_i from each
// of its two triangles: weights 2, 2, 2, 1. With the ring fixed on the unit
// square (1, 0), (0, 1), (-1, 0), (0, -1) the centre lands at
// (2·(1, 0) + 2·(0, 1) + 2·(-1, 0) + 1·(0, -1)) / 7 = (0, 1/7); uniform
// weights would give (0, 0).
TEST(TutteEmbedding, MeanValueWeightsByHand) {
  TriangleMesh m = fan(4);
  m.positions[3] = {0, -2, 0};
  const std::vector<std::optional<PlanePoint>> fixed = {PlanePoint{1, 0}, PlanePoint{0, 1}, PlanePoint{-1, 0},
                                                        PlanePoint{0, -1}, std::nullopt};
  const auto plane = tutte_embedding(5, m.triangles, fixed, m.positions);
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR((*plane)[4].u, 0.0, 1e-12);
  EXPECT_NEAR((*plane)[4].v, 1.0 / 7, 1e-12);
  const auto uniform = tutte_embedding(5, m.triangles, fixed);
  ASSERT_TRUE(uniform.has_value());
  EXPECT_NEAR((*uniform)[4].v, 0.0, 1e-12);
}

// A degenerate corner (the centre on a ring vertex: a zero-length edge and
// zero angles) has no mean value weights; its row falls back to uniform
// ones, so the centre lands at the mean of the fixed ring, as in the first
// test.
TEST(TutteEmbedding, DegenerateFanFallsBackToUniformWeights) {
  TriangleMesh m = fan(4);
  m.positions[4] = m.positions[0];
  std::vector<std::optional<PlanePoint>> fixed = {PlanePoint{4, 3}, PlanePoint{2, 4}, PlanePoint{1, 3},
                                                  PlanePoint{2, 2}, std::nullopt};
  const auto plane = tutte_embedding(5, m.triangles, fixed, m.positions);
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR((*plane)[4].u, 9.0 / 4, 1e-12);
  EXPECT_NEAR((*plane)[4].v, 3.0, 1e-12);
}

// A free vertex with no fixed one to reach: no solution.
TEST(TutteEmbedding, NothingFixedIsRefused) {
  const TriangleMesh m = fan(3);
  const std::vector<std::optional<PlanePoint>> fixed(4);
  EXPECT_FALSE(tutte_embedding(4, m.triangles, fixed).has_value());
}

// Neighbours of the 2 x 1 grid: triangles 0 (0,1,4), 1 (0,4,3), 2 (1,2,5),
// 3 (1,5,4). Edge 1-4 joins 0 and 3; edge 0-4 joins 0 and 1; edge 1-5
// joins 2 and 3; the rest are boundary edges.
TEST(TriangleNeighbours, SmallGridByHand) {
  const auto across = triangle_neighbours(grid(2, 1));
  ASSERT_EQ(across.size(), 4u);
  EXPECT_EQ(across[0], (std::array<std::uint32_t, 3>{kNoIndex, 3, 1}));
  EXPECT_EQ(across[1], (std::array<std::uint32_t, 3>{0, kNoIndex, kNoIndex}));
  EXPECT_EQ(across[2], (std::array<std::uint32_t, 3>{kNoIndex, kNoIndex, 3}));
  EXPECT_EQ(across[3], (std::array<std::uint32_t, 3>{2, kNoIndex, 0}));
}

// A patch grown on a flat grid (three layers around one triangle) maps to
// the plane and back: every point of its triangles returns to itself (to
// 1e-12), and every triangle comes out counter-clockwise.
TEST(InputPatch, FlatGridRoundTrip) {
  const TriangleMesh m = grid(8, 8);
  const auto across = triangle_neighbours(m);
  const std::uint32_t seed[] = {2 * (4 * 8 + 4)};  // the lower triangle of square (4, 4)
  const std::optional<InputPatch> patch = InputPatch::grow(m, across, seed, 3, 1000);
  ASSERT_TRUE(patch.has_value());
  EXPECT_GT(patch->num_triangles(), 10u);
  std::size_t checked = 0;
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    const Triangle& u = m.triangles[t];
    const Vec3d p = (m.positions[u[0]] + 2.0 * m.positions[u[1]] + 3.0 * m.positions[u[2]]) / 6.0;
    const std::optional<PlanePoint> q = patch->to_plane(t, p);
    if (!q) continue;  // not in the patch
    ++checked;
    const std::optional<Vec3d> back = patch->to_surface(*q);
    ASSERT_TRUE(back.has_value());
    EXPECT_LE(norm(*back - p), 1e-12);
    // Orientation: the plane images of the corners.
    const PlanePoint a = *patch->to_plane(t, m.positions[u[0]]), b = *patch->to_plane(t, m.positions[u[1]]),
                     c = *patch->to_plane(t, m.positions[u[2]]);
    EXPECT_GT(orient2(a, b, c), 0);
  }
  EXPECT_EQ(checked, patch->num_triangles());
}

// A flat grid folded at a right angle along x = 4 (a floor meeting a wall,
// as at fandisk's creases) is developable: the conformal flattening unfolds
// it to the flat grid up to a similarity. Every vertex pair's plane distance
// over its distance in the unfolded grid is one ratio (to 1e-9), and the
// pair across the fold from (2, 4) to (6, 4), 4 apart unfolded but 2√2 in
// 3D, has it too. (The mean value map onto a circle misses on 1,126 pairs,
// some by half.)
TEST(InputPatch, FoldedGridUnfoldsIsometrically) {
  const TriangleMesh flat = grid(8, 8);
  TriangleMesh m = flat;
  for (Vec3d& p : m.positions)
    if (p.x > 4) p = {4, p.y, p.x - 4};
  const auto across = triangle_neighbours(m);
  const std::uint32_t seed[] = {2 * (4 * 8 + 3)};  // the lower triangle of square (3, 4), beside the fold
  const std::optional<InputPatch> patch = InputPatch::grow(m, across, seed, 6, 1000);
  ASSERT_TRUE(patch.has_value());
  std::vector<std::optional<PlanePoint>> plane(m.positions.size());
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (std::uint32_t v : m.triangles[t])
      if (!plane[v]) plane[v] = patch->to_plane(t, m.positions[v]);
  std::vector<std::uint32_t> mapped;
  for (std::uint32_t v = 0; v < plane.size(); ++v)
    if (plane[v]) mapped.push_back(v);
  ASSERT_GT(mapped.size(), 30u);
  auto plane_distance = [&](std::uint32_t a, std::uint32_t b) {
    return std::hypot(plane[a]->u - plane[b]->u, plane[a]->v - plane[b]->v);
  };
  const std::uint32_t a = 4 * 9 + 2, b = 4 * 9 + 6;  // (2, 4) and (6, 4)
  ASSERT_TRUE(plane[a] && plane[b]);
  const double ratio = plane_distance(a, b) / 4.0;
  ASSERT_GT(ratio, 0);
  for (std::uint32_t x : mapped)
    for (std::uint32_t y : mapped) {
      if (x >= y) continue;
      const double unfolded = norm(flat.positions[x] - flat.positions[y]);
      EXPECT_NEAR(plane_distance(x, y), ratio * unfolded, 1e-9 * unfolded) << x << " " << y;
    }
}

// A closed surface (a tetrahedron) grown over everything has no boundary:
// no disk.
TEST(InputPatch, ClosedSurfaceIsNoDisk) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const auto across = triangle_neighbours(m);
  const std::uint32_t seed[] = {0};
  EXPECT_FALSE(InputPatch::grow(m, across, seed, 3, 1000).has_value());
}

}  // namespace
}  // namespace nmc
