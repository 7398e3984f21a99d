// Tests of the exact point–triangle distance: hand-computed answers in each
// of the seven Voronoi regions, an independent reference on random cases,
// dense sampling of the triangle as an upper bound, degenerate triangles.
#include "metric/point_triangle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace nmc::detail {
namespace {

using R = TriangleRegion;

// The right triangle of the hand computations.
constexpr Vec3d kA{0, 0, 0}, kB{1, 0, 0}, kC{0, 1, 0};

struct RegionCase {
  Vec3d p;
  R region;
  double d2;
  Vec3d closest;
};

TEST(PointTriangle, SevenRegionsOfARightTriangle) {
  // Each point is built in one region; d² and the closest point are worked
  // out by hand (all values are exact in binary, hence the tight tolerance:
  // a few roundings of numbers of size ≤ 14).
  const RegionCase cases[] = {
      {{0.25, 0.25, 2}, R::Face, 4.0, {0.25, 0.25, 0}},
      {{-1, -2, 3}, R::VertexA, 14.0, kA},
      {{2, -1, 1}, R::VertexB, 3.0, kB},
      {{-1, 3, 0}, R::VertexC, 5.0, kC},
      {{0.5, -2, 1}, R::EdgeAB, 5.0, {0.5, 0, 0}},
      {{1, 1, 1}, R::EdgeBC, 1.5, {0.5, 0.5, 0}},
      {{-3, 0.5, -1}, R::EdgeCA, 10.0, {0, 0.5, 0}},
  };
  for (const RegionCase& c : cases) {
    const PointTriangleResult r = closest_point_on_triangle(c.p, kA, kB, kC);
    SCOPED_TRACE(testing::Message() << "p = (" << c.p.x << ", " << c.p.y << ", " << c.p.z << ")");
    EXPECT_EQ(r.region, c.region);
    EXPECT_NEAR(r.squared_distance, c.d2, 1e-14);
    EXPECT_NEAR(norm(r.closest - c.closest), 0.0, 1e-14);
    EXPECT_EQ(point_triangle_squared_distance(c.p, kA, kB, kC), r.squared_distance);
  }
}

TEST(PointTriangle, PointsOnTheTriangleHaveDistanceZero) {
  // Corners exactly; an interior point to within its rounding (~1e-16).
  EXPECT_EQ(point_triangle_squared_distance(kA, kA, kB, kC), 0.0);
  EXPECT_EQ(point_triangle_squared_distance(kB, kA, kB, kC), 0.0);
  EXPECT_EQ(point_triangle_squared_distance(kC, kA, kB, kC), 0.0);
  EXPECT_EQ(point_triangle_squared_distance({0.25, 0.5, 0}, kA, kB, kC), 0.0);
  EXPECT_EQ(point_triangle_squared_distance({0.5, 0, 0}, kA, kB, kC), 0.0);
}

// An independent reference: the plane projection when it falls inside (by
// barycentric coordinates solved with Cramer's rule), otherwise the nearest of
// the three edges. It shares no branch logic with the region walk.
double reference_squared_distance(Vec3d p, Vec3d a, Vec3d b, Vec3d c) {
  const Vec3d e0 = b - a, e1 = c - a, w = p - a;
  const double m00 = dot(e0, e0), m01 = dot(e0, e1), m11 = dot(e1, e1);
  const double r0 = dot(w, e0), r1 = dot(w, e1);
  const double det = m00 * m11 - m01 * m01;
  double best = std::min({point_segment_squared_distance(p, a, b), point_segment_squared_distance(p, b, c),
                          point_segment_squared_distance(p, c, a)});
  if (det > 0) {
    const double u = (r0 * m11 - r1 * m01) / det, v = (r1 * m00 - r0 * m01) / det;
    if (u >= 0 && v >= 0 && u + v <= 1) best = std::min(best, squared_norm(p - (a + u * e0 + v * e1)));
  }
  return best;
}

Vec3d random_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

TEST(PointTriangle, RandomPointsAgreeWithAnIndependentReference) {
  std::mt19937_64 rng(12345);
  std::array<int, 7> seen{};
  for (int i = 0; i < 20000; ++i) {
    const Vec3d a = random_vec(rng, 1), b = random_vec(rng, 1), c = random_vec(rng, 1);
    const Vec3d p = random_vec(rng, 2);
    const PointTriangleResult r = closest_point_on_triangle(p, a, b, c);
    ++seen[static_cast<std::size_t>(r.region)];
    const double ref = reference_squared_distance(p, a, b, c);
    // Both are double computations of the same minimum over quantities of
    // size ≤ ~30; 1e-12 absolute leaves room for the reference's Cramer
    // solve on thin triangles.
    ASSERT_NEAR(r.squared_distance, ref, 1e-12 * (1 + ref)) << "case " << i;
    // The closest point is on the triangle and at the reported distance.
    ASSERT_NEAR(squared_norm(p - r.closest), r.squared_distance, 1e-12 * (1 + ref)) << "case " << i;
    ASSERT_LE(reference_squared_distance(r.closest, a, b, c), 1e-24 + 1e-20 * ref) << "case " << i;
  }
  for (int k = 0; k < 7; ++k) EXPECT_GT(seen[static_cast<std::size_t>(k)], 100) << "region " << k << " not covered";
}

TEST(PointTriangle, DenseSamplingOfTheTriangleBoundsTheDistance) {
  // The grid point nearest the true closest point q = a + u·ab + v·ac is
  // within (|ab| + |ac|)/n of q, so min over the grid of |p − g| lies in
  // [d, d + (|ab| + |ac|)/n]; the lower end has a 1e-12 rounding allowance.
  std::mt19937_64 rng(777);
  constexpr int n = 300;
  for (int i = 0; i < 40; ++i) {
    const Vec3d a = random_vec(rng, 1), b = random_vec(rng, 1), c = random_vec(rng, 1);
    const Vec3d p = random_vec(rng, 1.5);
    const double d = std::sqrt(point_triangle_squared_distance(p, a, b, c));
    double grid = std::numeric_limits<double>::infinity();
    for (int s = 0; s <= n; ++s) {
      for (int t = 0; s + t <= n; ++t) {
        const Vec3d g = a + (static_cast<double>(s) / n) * (b - a) + (static_cast<double>(t) / n) * (c - a);
        grid = std::min(grid, norm(p - g));
      }
    }
    EXPECT_GE(grid, d - 1e-12) << "case " << i;
    EXPECT_LE(grid, d + (norm(b - a) + norm(c - a)) / n) << "case " << i;
  }
}

TEST(PointTriangle, DegenerateTrianglesAreTheirEdges) {
  // Collinear corners: the triangle is the segment [a, c] (b between them).
  const Vec3d a{0, 0, 0}, b{1, 0, 0}, c{3, 0, 0};
  PointTriangleResult r = closest_point_on_triangle({2, 4, 0}, a, b, c);
  EXPECT_EQ(r.squared_distance, 16.0);  // exact: to (2, 0, 0)
  EXPECT_EQ(r.closest, (Vec3d{2, 0, 0}));
  r = closest_point_on_triangle({-3, 0, 4}, a, b, c);
  EXPECT_EQ(r.squared_distance, 25.0);  // to the end a
  EXPECT_EQ(r.region, R::VertexA);
  // A repeated corner: the segment [a, b].
  r = closest_point_on_triangle({0.5, 0, 2}, a, b, b);
  EXPECT_EQ(r.squared_distance, 4.0);
  EXPECT_EQ(r.region, R::EdgeAB);
  // All three corners equal: a point.
  EXPECT_EQ(point_triangle_squared_distance({1, 2, 2}, a, a, a), 9.0);
  // Random collinear triangles against the segment distance.
  std::mt19937_64 rng(99);
  for (int i = 0; i < 1000; ++i) {
    const Vec3d o = random_vec(rng, 1), dir = random_vec(rng, 1), p = random_vec(rng, 2);
    const Vec3d q0 = o, q1 = o + 0.5 * dir, q2 = o + 2.0 * dir;  // collinear only up to rounding
    const double got = point_triangle_squared_distance(p, q0, q1, q2);
    const double seg = std::min({point_segment_squared_distance(p, q0, q1), point_segment_squared_distance(p, q1, q2),
                                 point_segment_squared_distance(p, q2, q0)});
    // The rounded corners may make a sliver of width ~1e-16 instead of a
    // segment; the distances then differ by at most about that much.
    ASSERT_NEAR(std::sqrt(got), std::sqrt(seg), 1e-12) << "case " << i;
  }
}

TEST(PointTriangle, SliversStayAccurate) {
  // A needle of width 1e-9: the region signs are products of nearly
  // cancelling dot products, the answer must still match the reference.
  std::mt19937_64 rng(4242);
  for (int i = 0; i < 5000; ++i) {
    const Vec3d a = random_vec(rng, 1), b = random_vec(rng, 1);
    const Vec3d c = 0.5 * (a + b) + 1e-9 * random_vec(rng, 1);
    const Vec3d p = random_vec(rng, 2);
    const double got = std::sqrt(point_triangle_squared_distance(p, a, b, c));
    const double ref = std::sqrt(reference_squared_distance(p, a, b, c));
    // Differences of order the width times the rounding are allowed.
    ASSERT_NEAR(got, ref, 1e-12) << "case " << i;
  }
}

}  // namespace
}  // namespace nmc::detail
