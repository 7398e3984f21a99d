// Tests of the METRO sample set: vertices first, area-uniform faces, zero-area
// faces never hit, chunks reproducible on their own.
#include "metric/surface_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "metric/point_triangle.h"

namespace nmc::detail {
namespace {

// Two triangles of areas 1/2 and 3/2 (ratio 1:3), a zero-area triangle and
// one unreferenced vertex (index 3).
TriangleMesh two_triangles_and_a_degenerate() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {100, 100, 100}, {3, 0, 5},
                 {0, 1, 5}, {0, 0, 5}, {1, 1, 1}, {2, 2, 2},       {3, 3, 3}};
  m.triangles = {{0, 1, 2}, {7, 8, 9} /* collinear */, {6, 4, 5}};
  return m;
}

TEST(SurfaceSampling, VerticesFirstThenFaceSamples) {
  const TriangleMesh m = two_triangles_and_a_degenerate();
  const SurfaceSampler sampler(m);
  EXPECT_EQ(sampler.vertex_count(), 9u);  // all but the unreferenced index 3
  EXPECT_EQ(sampler.sample_count(1), 10u);
  EXPECT_EQ(sampler.sample_count(1000), 1009u);
  std::vector<SurfaceSample> s;
  sampler.generate_chunk(7, 0, 20, s);
  ASSERT_EQ(s.size(), 20u);
  const std::uint32_t expected_vertices[] = {0, 1, 2, 4, 5, 6, 7, 8, 9};
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(s[i].face, SurfaceSample::kVertexSample);
    EXPECT_EQ(s[i].p, m.positions[expected_vertices[i]]);
  }
  for (std::size_t i = 9; i < 20; ++i) EXPECT_NE(s[i].face, SurfaceSample::kVertexSample);
}

TEST(SurfaceSampling, FaceSamplesAreAreaUniformAndOnTheirFace) {
  const TriangleMesh m = two_triangles_and_a_degenerate();
  const SurfaceSampler sampler(m);
  constexpr std::size_t total = 200'000;
  std::vector<SurfaceSample> s;
  for (std::size_t chunk = 0; chunk * kSampleChunk < total; ++chunk) sampler.generate_chunk(3, chunk, total, s);
  ASSERT_EQ(s.size(), total);
  std::size_t on_small = 0, faces = 0;
  Vec3d centroid_small{};
  for (const SurfaceSample& x : s) {
    if (x.face == SurfaceSample::kVertexSample) continue;
    ++faces;
    ASSERT_NE(x.face, 1u) << "the zero-area face was sampled";
    const Triangle& t = m.triangles[x.face];
    // On its face up to the rounding of the barycentric combination.
    ASSERT_LE(point_triangle_squared_distance(x.p, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]), 1e-28);
    if (x.face == 0) {
      ++on_small;
      centroid_small += x.p;
    }
  }
  // Binomial(faces, 1/4): σ = sqrt(n·p·(1−p)) ≈ 194; allow 5σ.
  const double n = static_cast<double>(faces);
  EXPECT_NEAR(static_cast<double>(on_small), n / 4, 5 * std::sqrt(n * 0.25 * 0.75));
  // Uniform inside the triangle: the mean is the centroid (1/3, 1/3, 0);
  // σ of one coordinate is sqrt(1/18) ≈ 0.236, over ~50K samples ≈ 1.1e-3;
  // allow 5σ.
  centroid_small = centroid_small / static_cast<double>(on_small);
  EXPECT_NEAR(centroid_small.x, 1.0 / 3, 5.5e-3);
  EXPECT_NEAR(centroid_small.y, 1.0 / 3, 5.5e-3);
}

TEST(SurfaceSampling, ChunksAreReproducibleAloneAndDependOnTheSeed) {
  const TriangleMesh m = two_triangles_and_a_degenerate();
  const SurfaceSampler sampler(m);
  std::vector<SurfaceSample> a, b, c;
  sampler.generate_chunk(11, 5, 100'000, a);
  sampler.generate_chunk(11, 5, 100'000, b);
  sampler.generate_chunk(12, 5, 100'000, c);
  ASSERT_EQ(a.size(), kSampleChunk);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].p, b[i].p);
  EXPECT_NE(a[0].p, c[0].p);
}

TEST(SurfaceSampling, UniformIsInHalfOpenUnitInterval) {
  Xoshiro256 rng(0);
  double lo = 1, hi = 0, sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  // Mean 1/2, σ of the mean = sqrt(1/12 / 1e5) ≈ 9.1e-4; 5σ.
  EXPECT_NEAR(sum / 100000, 0.5, 4.6e-3);
}

}  // namespace
}  // namespace nmc::detail
