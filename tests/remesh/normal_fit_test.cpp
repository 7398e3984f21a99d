// The least-squares normal fit of a remesh (src/remesh/normal_fit.h).
#include "remesh/normal_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nmc/generate.h"
#include "nmc/metric.h"
#include "support/semi_regular_families.h"
#include "wavelet/stencil.h"
#include "wavelet/wavelet.h"

namespace nmc {
namespace {

using test::pierced_sphere;
using test::SphereHierarchy;

double psnr(const TriangleMesh& input, const SemiRegularMesh& mesh, const std::vector<Vec3d>& positions) {
  MetricOptions metric;
  metric.samples = 200000;
  return measure_error(input, mesh.extract(positions), metric).value().psnr_db();
}

// The fit keeps every detail's tangential parts (the mesh stays normal),
// leaves the base where it was, and brings the chord surface closer to the
// sphere. Measured against a 20,480-face icosphere, 3 levels: uniform 61.93
// -> 72.93 dB, adaptive (60 % of the faces split per level) 50.53 -> 59.07
// (the faces are chords inside the sphere; the fit moves the vertices out by
// about half their sagitta).
TEST(NormalFit, KeepsTheMeshNormalAndBringsItCloser) {
  for (double fraction : {1.0, 0.6}) {
    SCOPED_TRACE(fraction);
    SphereHierarchy h = pierced_sphere(3, fraction);
    const TriangleMesh input = make_icosphere(5);
    const std::vector<Vec3d> before = h.positions;
    const WaveletCoefficients c0 = forward_transform(h.mesh, before, WaveletTransform::Butterfly).value();
    Result<InputSurface> surface = InputSurface::build(input, 2);
    ASSERT_TRUE(surface.ok()) << surface.status().message();
    const NormalFitStats stats = fit_normal_offsets(*surface, h.mesh, h.positions);
    EXPECT_EQ(stats.moved_vertices, h.mesh.num_vertices() - h.mesh.num_base_vertices());
    const WaveletCoefficients c1 = forward_transform(h.mesh, h.positions, WaveletTransform::Butterfly).value();
    ASSERT_EQ(c0.details.size(), c1.details.size());
    std::size_t moved = 0;
    for (std::size_t i = 0; i < c1.details.size(); ++i) {
      EXPECT_LE(std::hypot(c0.details[i].y, c0.details[i].z), 1e-14) << i;  // pierced: normal to begin with
      EXPECT_LE(std::hypot(c1.details[i].y, c1.details[i].z), 1e-12) << i;
      moved += std::abs(c1.details[i].x - c0.details[i].x) > 1e-6;
    }
    EXPECT_GT(moved, c1.details.size() / 2);
    for (std::size_t v = 0; v < h.mesh.num_base_vertices(); ++v) EXPECT_EQ(h.positions[v], before[v]) << v;
    const double gain = psnr(input, h.mesh, h.positions) - psnr(input, h.mesh, before);
    EXPECT_GE(gain, 6.0) << "fit gained " << gain << " dB";
    EXPECT_GT(stats.max_offset, 0.0);
    EXPECT_LE(stats.rms_offset, stats.max_offset);
  }
}

// Where the details have tangential parts (a non-normal hierarchy: odd
// vertices at their edge midpoints plus a random offset), the fit changes
// the normal parts only: every tangential coordinate comes back unchanged
// (to rounding) from the re-synthesis.
TEST(NormalFit, KeepsTangentialDetails) {
  const TriangleMesh base = make_icosahedron();
  SemiRegularMesh mesh = test::refine(base, 3, 0.6, 11);
  std::vector<Vec3d> positions = test::displaced_positions(mesh, base, 0.05, 5);
  const WaveletCoefficients c0 = forward_transform(mesh, positions, WaveletTransform::Butterfly).value();
  const TriangleMesh input = make_icosphere(5);
  Result<InputSurface> surface = InputSurface::build(input, 2);
  ASSERT_TRUE(surface.ok());
  fit_normal_offsets(*surface, mesh, positions);
  const WaveletCoefficients c1 = forward_transform(mesh, positions, WaveletTransform::Butterfly).value();
  std::size_t tangential = 0, moved = 0;
  for (std::size_t i = 0; i < c0.details.size(); ++i) {
    EXPECT_NEAR(c1.details[i].y, c0.details[i].y, 1e-12) << i;
    EXPECT_NEAR(c1.details[i].z, c0.details[i].z, 1e-12) << i;
    tangential += std::hypot(c0.details[i].y, c0.details[i].z) > 1e-3;
    moved += std::abs(c1.details[i].x - c0.details[i].x) > 1e-4;
  }
  EXPECT_GT(tangential, c0.details.size() / 2);  // the test means something
  EXPECT_GT(moved, c0.details.size() / 2);
}

// More iterations never lose (within the metric's sampling noise, 0.05 dB).
TEST(NormalFit, IterationsDoNotLose) {
  const TriangleMesh input = make_icosphere(5);
  double previous = -1e300;
  for (int iterations : {0, 1, 2, 3}) {
    SphereHierarchy h = pierced_sphere(3, 1.0);
    NormalFitOptions options;
    options.iterations = iterations;
    Result<InputSurface> surface = InputSurface::build(input, 2);
    ASSERT_TRUE(surface.ok());
    fit_normal_offsets(*surface, h.mesh, h.positions, options);
    const double p = psnr(input, h.mesh, h.positions);
    EXPECT_GE(p, previous - 0.05) << iterations << " iterations";
    previous = p;
  }
}

// Where the input is the plane the hierarchy already lies in, there is
// nothing to fit: every vertex stays (hand-computed: every residual is 0).
TEST(NormalFit, APlaneStaysPut) {
  const TriangleMesh base = make_plane_grid(3);
  SemiRegularMesh mesh = test::refine(base, 3, 1.0, 1);
  std::vector<Vec3d> positions(base.positions.begin(), base.positions.end());
  positions.resize(mesh.num_vertices());
  Stencil scratch;
  for (std::uint32_t v = static_cast<std::uint32_t>(mesh.num_base_vertices()); v < mesh.num_vertices(); ++v)
    positions[v] = butterfly_predict(mesh, mesh.birth_level(v) - 1, mesh.parent_edge(v), positions, scratch);
  const std::vector<Vec3d> before = positions;
  const TriangleMesh plane = make_plane_grid(16);
  Result<InputSurface> surface = InputSurface::build(plane, 2);
  ASSERT_TRUE(surface.ok());
  const NormalFitStats stats = fit_normal_offsets(*surface, mesh, positions);
  EXPECT_LE(stats.max_offset, 1e-12);
  // The grid's boundary vertices are not moved at all.
  for (std::size_t v = 0; v < positions.size(); ++v)
    if (mesh.is_boundary_vertex(static_cast<std::uint32_t>(v))) {
      EXPECT_EQ(positions[v], before[v]) << v;
    }
}

// The same bytes whatever the thread count.
TEST(NormalFit, ThreadCountDoesNotChangeTheResult) {
  const TriangleMesh input = make_icosphere(5);
  std::vector<std::vector<Vec3d>> results;
  for (unsigned threads : {1u, 2u, 3u}) {
    SphereHierarchy h = pierced_sphere(3, 0.6);
    NormalFitOptions options;
    options.threads = threads;
    Result<InputSurface> surface = InputSurface::build(input, 2);
    ASSERT_TRUE(surface.ok());
    fit_normal_offsets(*surface, h.mesh, h.positions, options);
    results.push_back(h.positions);
  }
  for (std::size_t i = 1; i < results.size(); ++i)
    for (std::size_t v = 0; v < results[0].size(); ++v) ASSERT_EQ(results[i][v], results[0][v]) << v;
}

}  // namespace
}  // namespace nmc
