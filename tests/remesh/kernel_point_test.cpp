// The max-min-area point of a vertex's ring (src/remesh/kernel_point.h),
// against values worked out by hand.
#include "remesh/kernel_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace nmc {
namespace {

// The faces (x, p_i, p_{i+1}) of a ring p_0..p_{n-1} in the plane z = 0,
// their areas along +z; `reversed` turns every face over.
std::vector<KernelFace> ring_faces(const std::vector<Vec3d>& ring, bool reversed = false) {
  std::vector<KernelFace> faces;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec3d a = ring[i], b = ring[(i + 1) % ring.size()];
    faces.push_back(reversed ? KernelFace{b, a, {0, 0, 1}} : KernelFace{a, b, {0, 0, 1}});
  }
  return faces;
}

std::vector<Vec3d> hexagon() {
  std::vector<Vec3d> ring;
  for (int i = 0; i < 6; ++i) {
    const double angle = i * std::numbers::pi / 3;
    ring.push_back({std::cos(angle), std::sin(angle), 0});
  }
  return ring;
}

// A regular hexagon of circumradius 1: each area is half the edge (1) times
// the point's distance from the edge's line, so the best point is the
// incentre (the origin), where every face has area ½ · √3/2 = √3/4. The
// answer does not depend on where the vertex starts in the plane, inside
// the ring or outside it (a fold).
TEST(KernelPoint, RegularHexagonGivesItsCentre) {
  for (const Vec3d start : {Vec3d{0.5, 0.2, 0}, Vec3d{1.5, 0, 0}, Vec3d{-3, 2, 0}}) {
    double area = 0;
    const auto x = max_min_area_point(start, {0, 0, 1}, ring_faces(hexagon()), &area);
    ASSERT_TRUE(x.has_value());
    EXPECT_LE(norm(*x), 1e-12) << x->x << " " << x->y << " " << x->z;
    EXPECT_NEAR(area, std::sqrt(3.0) / 4, 1e-12);
  }
}

// A diamond (±1, 0), (0, ±1): edges √2 long, the incentre at distance 1/√2
// from each: area ½ · √2 · 1/√2 = ½ at the origin. The plane is z = 0.3
// here: the point stays in it, and the areas (along +z) are the same.
TEST(KernelPoint, DiamondAndAPlaneAboveTheRing) {
  const std::vector<Vec3d> ring{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  double area = 0;
  const auto x = max_min_area_point({0.7, -0.6, 0.3}, {0, 0, 1}, ring_faces(ring), &area);
  ASSERT_TRUE(x.has_value());
  EXPECT_LE(norm(*x - Vec3d{0, 0, 0.3}), 1e-12);
  EXPECT_NEAR(area, 0.5, 1e-12);
}

// Every face turned over: no point turns them all back. The best is still
// the centre, where each is −√3/4 (the signed distances from the six edge
// lines sum to 6 · √3/2 everywhere, so their largest is smallest there):
// the reported area says the kernel is empty.
TEST(KernelPoint, AnEmptyKernelReportsANegativeArea) {
  double area = 0;
  const auto x = max_min_area_point({0.2, 0.1, 0}, {0, 0, 1}, ring_faces(hexagon(), true), &area);
  ASSERT_TRUE(x.has_value());
  EXPECT_LE(norm(*x), 1e-12);
  EXPECT_NEAR(area, -std::sqrt(3.0) / 4, 1e-12);
}

// Fewer than three faces have no triple to solve.
TEST(KernelPoint, TwoFacesGiveNothing) {
  const std::vector<KernelFace> faces{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}}};
  EXPECT_FALSE(max_min_area_point({0, 0, 0}, {0, 0, 1}, faces).has_value());
}

}  // namespace
}  // namespace nmc
