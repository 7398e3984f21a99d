// Tests of the BVH nearest-triangle query against brute force: the float
// BVH must never cull the true nearest triangle, so the answers are equal to
// the last bit (both take the minimum of the same point_triangle values).
#include "metric/distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "metric/point_triangle.h"
#include "nmc/generate.h"

namespace nmc::detail {
namespace {

double brute_force(const TriangleMesh& m, Vec3d p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : m.triangles) {
    best = std::min(best, point_triangle_squared_distance(p, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]));
  }
  return best;
}

// A torus and a small sphere, scaled into [-1, 1]³ as the facade does.
TriangleMesh target() {
  TriangleMesh m = make_torus(40, 16, 0.6, 0.25);
  const TriangleMesh s = make_icosphere(2, 0.2);
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (const Vec3d& p : s.positions) m.positions.push_back(p + Vec3d{0, 0, 0.5});
  for (const Triangle& t : s.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

void expect_matches_brute_force(const TriangleMesh& m) {
  Result<std::unique_ptr<NearestTriangleQuery>> q = NearestTriangleQuery::build(m, 2);
  ASSERT_TRUE(q.ok()) << q.status().message();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::uniform_int_distribution<std::size_t> pick(0, m.triangles.size() - 1);
  std::uniform_real_distribution<double> tiny(-1e-7, 1e-7);
  std::uint32_t hint = std::numeric_limits<std::uint32_t>::max();
  for (int i = 0; i < 3000; ++i) {
    Vec3d p;
    if (i % 2 == 0) {
      p = {u(rng), u(rng), u(rng)};  // anywhere, near or far
    } else {
      // Within float rounding of the surface, where a float box could
      // wrongly cull the true nearest triangle without the margin.
      const Triangle& t = m.triangles[pick(rng)];
      p = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0 + Vec3d{tiny(rng), tiny(rng), tiny(rng)};
    }
    // Random hints, including bad ones, must not change the answer.
    if (i % 3 == 0) hint = static_cast<std::uint32_t>(pick(rng));
    ASSERT_EQ(q.value()->squared_distance(p, hint), brute_force(m, p)) << "query " << i;
  }
}

TEST(NearestTriangleQuery, MatchesBruteForceExactly) { expect_matches_brute_force(target()); }

// closest_point returns a point at the brute-force distance (to rounding)
// that lies on the surface (distance 0 to it, to rounding).
TEST(NearestTriangleQuery, ClosestPointIsAtTheNearestDistance) {
  const TriangleMesh m = target();
  Result<std::unique_ptr<NearestTriangleQuery>> q = NearestTriangleQuery::build(m, 1);
  ASSERT_TRUE(q.ok()) << q.status().message();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    const Vec3d p{u(rng), u(rng), u(rng)};
    std::uint32_t hint = std::numeric_limits<std::uint32_t>::max();
    const Vec3d c = q.value()->closest_point(p, hint);
    EXPECT_NEAR(norm(c - p), std::sqrt(brute_force(m, p)), 1e-12) << "query " << i;
    EXPECT_LE(brute_force(m, c), 1e-24) << "query " << i;
  }
}

TEST(NearestTriangleQuery, MatchesBruteForceOnAMeshFullOfSlivers) {
  // Marching-tetrahedra output: many needles and caps, where the plane
  // rejection test is disabled or close to its limits.
  MoleculeOptions options;
  options.resolution = 16;
  Result<TriangleMesh> m = generate_molecule(options);
  ASSERT_TRUE(m.ok()) << m.status().message();
  double max_abs = 0;
  for (const Vec3d& p : m->positions) max_abs = std::max({max_abs, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  for (Vec3d& p : m->positions) p = p / max_abs;  // into [-1, 1]³ as the facade does
  expect_matches_brute_force(*m);
}

TEST(NearestTriangleQuery, SharedFacesAreFoundWhateverTheNumbering) {
  const TriangleMesh a = make_icosphere(1);
  TriangleMesh b = a;
  for (Triangle& t : b.triangles) t = {t[1], t[0], t[2]};  // flipped
  b.triangles.erase(b.triangles.begin());                  // and one face missing
  b.positions[a.triangles[5][0]].x += 1e-12;               // and the 5 faces around a vertex moved
  const std::vector<std::uint8_t> shared = faces_shared_with(a, b);
  std::size_t count = 0;
  for (std::uint8_t s : shared) count += s;
  EXPECT_EQ(shared[0], 0);
  EXPECT_EQ(shared[5], 0);
  EXPECT_EQ(count, a.triangles.size() - 1 - 5);
}

}  // namespace
}  // namespace nmc::detail
