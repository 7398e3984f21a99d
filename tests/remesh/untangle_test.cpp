// The untangling of a remesh's flipped faces (src/remesh/untangle.h).
#include "remesh/untangle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "nmc/generate.h"
#include "nmc/metric.h"
#include "support/semi_regular_families.h"
#include "wavelet/stencil.h"
#include "wavelet/wavelet.h"

namespace nmc {
namespace {

using test::pierce_sphere_from;
using test::pierced_sphere;
using test::SphereHierarchy;

std::size_t count_flipped(const InputSurface& input, const SemiRegularMesh& mesh, const std::vector<Vec3d>& positions) {
  std::size_t flipped = 0;
  for (const Triangle& t : mesh.extract(positions).triangles) {
    std::uint32_t hint = kNoIndex;
    flipped += input.turned_over(positions[t[0]], positions[t[1]], positions[t[2]], hint);
  }
  return flipped;
}

// The largest tangential part of a Butterfly detail over the vertices
// flagged normal.
double max_tangential_of_normal(const SemiRegularMesh& mesh, const std::vector<Vec3d>& positions,
                                const std::vector<char>& non_normal) {
  const WaveletCoefficients c = forward_transform(mesh, positions, WaveletTransform::Butterfly).value();
  double worst = 0;
  for (std::size_t v = mesh.num_base_vertices(); v < mesh.num_vertices(); ++v)
    if (!non_normal[v]) {
      const Vec3d& d = c.details[v - mesh.num_base_vertices()];
      worst = std::max(worst, std::hypot(d.y, d.z));
    }
  return worst;
}

// A pierced unit sphere (3 levels) with one level-2 vertex pushed past the
// end of its parent edge, 1.5 times its distance from it, and back onto the
// sphere; the finer levels pierced again from there. The pushed vertex is
// off its line (non-normal), every other odd vertex normal, and the faces
// around the pushed vertex and its descendants turn over.
struct Folded {
  SphereHierarchy h;
  std::vector<char> non_normal;
  std::uint32_t pushed = 0;
};
Folded folded_sphere() {
  Folded f{pierced_sphere(3, 1.0), {}, 0};
  const SemiRegularMesh& mesh = f.h.mesh;
  const std::vector<std::size_t> offsets = level_vertex_offsets(mesh);
  f.pushed = static_cast<std::uint32_t>(offsets[1]);  // the first vertex born at level 2
  const EdgeRef e = mesh.parent_edge(f.pushed);
  const Vec3d a = f.h.positions[mesh.corners(1, e.face)[e.k]];
  const Vec3d p = a + 1.5 * (a - f.h.positions[f.pushed]);
  f.h.positions[f.pushed] = p / norm(p);
  pierce_sphere_from(mesh, f.h.positions, static_cast<std::uint32_t>(offsets[2]));
  f.non_normal.assign(mesh.num_vertices(), 0);
  f.non_normal[f.pushed] = 1;
  return f;
}

// The fold is undone: no face turned over (measured: 8 before, 0
// after), the surface comes closer to the sphere (59.76 -> 60.25 dB: the
// fold covers a small part of it), every vertex still flagged normal
// has a Butterfly detail without tangential parts, and the non-normal flags
// grow by at most the vertices moved.
TEST(Untangle, UndoesAFoldAndKeepsTheOthersNormal) {
  Folded f = folded_sphere();
  const TriangleMesh input = make_icosphere(5);
  Result<InputSurface> surface = InputSurface::build(input, 2);
  ASSERT_TRUE(surface.ok()) << surface.status().message();
  const std::size_t before = count_flipped(*surface, f.h.mesh, f.h.positions);
  ASSERT_GE(before, 4u);  // the test means something
  EXPECT_LE(max_tangential_of_normal(f.h.mesh, f.h.positions, f.non_normal), 1e-12);
  MetricOptions metric;
  metric.samples = 100000;
  const double psnr_before = measure_error(input, f.h.mesh.extract(f.h.positions), metric).value().psnr_db();

  const UntangleStats stats = untangle_flipped_faces(*surface, f.h.mesh, f.h.positions, f.non_normal);
  EXPECT_EQ(stats.flipped_before, before);
  EXPECT_EQ(stats.flipped_after, count_flipped(*surface, f.h.mesh, f.h.positions));
  EXPECT_EQ(stats.flipped_after, 0u);
  EXPECT_GE(stats.moved_vertices + stats.followed_vertices, 1u);
  EXPECT_LE(max_tangential_of_normal(f.h.mesh, f.h.positions, f.non_normal), 1e-12);
  std::size_t flagged = 0;
  for (char c : f.non_normal) flagged += c != 0;
  EXPECT_LE(flagged, 1 + stats.moved_vertices);
  const double psnr_after = measure_error(input, f.h.mesh.extract(f.h.positions), metric).value().psnr_db();
  EXPECT_GT(psnr_after, psnr_before + 0.2)
      << psnr_before << " -> " << psnr_after << " moved " << stats.moved_vertices << " followed "
      << stats.followed_vertices << " flips " << stats.flipped_before << " -> " << stats.flipped_after;
}

// With no budget for non-normal vertices, no vertex leaves its line: the
// flags stay as they were and every normal vertex stays normal.
TEST(Untangle, ANormalityBudgetOfZeroMovesVerticesOnlyAlongTheirLines) {
  Folded f = folded_sphere();
  const std::vector<char> flags = f.non_normal;
  const TriangleMesh input = make_icosphere(5);
  Result<InputSurface> surface = InputSurface::build(input, 2);
  ASSERT_TRUE(surface.ok());
  UntangleOptions options;
  options.max_non_normal_fraction = 0;
  const UntangleStats stats = untangle_flipped_faces(*surface, f.h.mesh, f.h.positions, f.non_normal, options);
  EXPECT_EQ(f.non_normal, flags);
  // The pushed vertex is non-normal already, so it may still move: measured
  // 8 flipped faces -> 0.
  EXPECT_EQ(stats.flipped_after, 0u);
  EXPECT_LE(max_tangential_of_normal(f.h.mesh, f.h.positions, f.non_normal), 1e-12);
  // Base vertices are not odd vertices: they may move.
  for (std::uint32_t v = static_cast<std::uint32_t>(f.h.mesh.num_base_vertices()); v < f.h.mesh.num_vertices(); ++v)
    if (f.non_normal[v] && v != f.pushed) ADD_FAILURE() << v;
}

// On the surface (a remesh without the fit): every vertex the untangling
// moves lies on the input afterwards (moved ones at input points, followers
// where their new line meets it), and the normal ones stay normal. The
// sphere's own vertices lie on the unit sphere, not on the icosphere input,
// so only the changed ones are checked.
TEST(Untangle, OnTheSurfaceEveryChangedVertexLiesOnTheInput) {
  Folded f = folded_sphere();
  const std::vector<Vec3d> before = f.h.positions;
  const TriangleMesh input = make_icosphere(5);
  Result<InputSurface> surface = InputSurface::build(input, 2);
  ASSERT_TRUE(surface.ok());
  UntangleOptions options;
  options.on_surface = true;
  const UntangleStats stats = untangle_flipped_faces(*surface, f.h.mesh, f.h.positions, f.non_normal, options);
  EXPECT_LT(stats.flipped_after, stats.flipped_before);
  std::size_t changed = 0;
  for (std::size_t v = 0; v < before.size(); ++v) {
    if (f.h.positions[v] == before[v]) continue;
    ++changed;
    std::uint32_t hint = kNoIndex;
    EXPECT_LE(surface->distance(f.h.positions[v], hint), 1e-9) << v;
  }
  EXPECT_GE(changed, 1u);
  EXPECT_EQ(changed, stats.moved_vertices + stats.followed_vertices);
  EXPECT_LE(max_tangential_of_normal(f.h.mesh, f.h.positions, f.non_normal), 1e-12);
}

// InputSurface::line_hit_near on a unit icosphere: a line through the
// centre meets it where the line's point lies on the input (to 1e-12) and
// on the line; a line that misses the sphere gives nothing.
TEST(InputSurface, LineHitNear) {
  const TriangleMesh input = make_icosphere(3);
  Result<InputSurface> surface = InputSurface::build(input, 1);
  ASSERT_TRUE(surface.ok());
  const Vec3d d = Vec3d{0.3, 0.5, 0.8} / norm(Vec3d{0.3, 0.5, 0.8});
  const std::optional<Vec3d> hit = surface->line_hit_near({0, 0, 0}, d, 1.1 * d, 1e-12);
  ASSERT_TRUE(hit.has_value());
  std::uint32_t hint = kNoIndex;
  EXPECT_LE(surface->distance(*hit, hint), 1e-12);
  EXPECT_LE(norm(cross(*hit, d)), 1e-12);
  EXPECT_GT(dot(*hit, d), 0.9);  // the crossing near the start, not the far one
  EXPECT_LE(norm(*hit), 1.0 + 1e-12);
  EXPECT_FALSE(surface->line_hit_near({5, 0, 0}, {0, 0, 1}, {5, 0, 0}, 1e-12).has_value());
}

// Nothing turned over: nothing moves, bit for bit.
TEST(Untangle, NothingFlippedNothingMoves) {
  SphereHierarchy h = pierced_sphere(3, 0.6);
  const std::vector<Vec3d> before = h.positions;
  std::vector<char> non_normal(h.mesh.num_vertices(), 0);
  const TriangleMesh input = make_icosphere(5);  // outlives the query
  Result<InputSurface> surface = InputSurface::build(input, 2);
  ASSERT_TRUE(surface.ok());
  const UntangleStats stats = untangle_flipped_faces(*surface, h.mesh, h.positions, non_normal);
  EXPECT_EQ(stats.flipped_before, 0u);
  EXPECT_EQ(stats.moved_vertices, 0u);
  EXPECT_EQ(h.positions, before);
}

// A pierced unit sphere (5 levels) whose four-ring region around a level-2
// vertex is given a half turn about that vertex's normal (then put back on
// the sphere): the faces inside keep their orientation, but the two rings
// of faces joining the region to the rest are twisted through each other,
// which moving vertices one at a time does not mend. Every vertex whose
// detail gained a tangential part is flagged non-normal. The untangling
// leaves no face turned over (measured: 24 -> 0, and 19 left without its
// region re-embedding, untangle.h 4), brings the surface back close to the
// sphere (68.53 -> 96.12 dB), and every vertex still flagged normal keeps a
// detail without tangential parts.
TEST(Untangle, UndoesAHalfTurnedRegion) {
  SphereHierarchy h = pierced_sphere(5, 1.0);
  const SemiRegularMesh& mesh = h.mesh;
  const auto centre = static_cast<std::uint32_t>(level_vertex_offsets(mesh)[1]);
  const TriangleMesh finest = mesh.extract(h.positions);
  std::vector<char> in_region(mesh.num_vertices(), 0);
  in_region[centre] = 1;
  for (int ring = 0; ring < 4; ++ring) {
    std::vector<char> grown = in_region;
    for (const Triangle& t : finest.triangles)
      if (in_region[t[0]] || in_region[t[1]] || in_region[t[2]])
        for (std::uint32_t u : t) grown[u] = 1;
    in_region = grown;
  }
  const Vec3d c = h.positions[centre];
  const Vec3d axis = cross(c, std::abs(c.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0});
  const Vec3d t1 = axis / norm(axis), t2 = cross(c / norm(c), t1);  // tangents at c
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v)
    if (in_region[v]) {
      const Vec3d d = h.positions[v] - c;
      const Vec3d p = h.positions[v] - 2.0 * dot(d, t1) * t1 - 2.0 * dot(d, t2) * t2;
      h.positions[v] = p / norm(p);
    }
  std::vector<char> non_normal(mesh.num_vertices(), 0);
  const WaveletCoefficients coefficients = forward_transform(mesh, h.positions, WaveletTransform::Butterfly).value();
  for (std::size_t v = mesh.num_base_vertices(); v < mesh.num_vertices(); ++v) {
    const Vec3d& d = coefficients.details[v - mesh.num_base_vertices()];
    non_normal[v] = std::hypot(d.y, d.z) > 1e-12;
  }
  const TriangleMesh input = make_icosphere(5);
  Result<InputSurface> surface = InputSurface::build(input, 2);
  ASSERT_TRUE(surface.ok());
  const std::size_t before = count_flipped(*surface, mesh, h.positions);
  ASSERT_GE(before, 20u);  // the test means something
  MetricOptions metric;
  metric.samples = 100000;
  const double psnr_before = measure_error(input, mesh.extract(h.positions), metric).value().psnr_db();
  UntangleOptions options;
  options.reembed_regions = true;
  const UntangleStats stats = untangle_flipped_faces(*surface, mesh, h.positions, non_normal, options);
  EXPECT_EQ(stats.flipped_before, before);
  EXPECT_EQ(stats.flipped_after, 0u);
  EXPECT_EQ(count_flipped(*surface, mesh, h.positions), 0u);
  EXPECT_LE(max_tangential_of_normal(mesh, h.positions, non_normal), 1e-12);
  const double psnr_after = measure_error(input, mesh.extract(h.positions), metric).value().psnr_db();
  EXPECT_GT(psnr_after, psnr_before + 10.0) << psnr_before << " -> " << psnr_after;
}

// The same input gives the same positions.
TEST(Untangle, IsDeterministic) {
  Folded a = folded_sphere(), b = folded_sphere();
  const TriangleMesh input = make_icosphere(5);  // outlives the query
  Result<InputSurface> surface = InputSurface::build(input, 2);
  ASSERT_TRUE(surface.ok());
  untangle_flipped_faces(*surface, a.h.mesh, a.h.positions, a.non_normal);
  untangle_flipped_faces(*surface, b.h.mesh, b.h.positions, b.non_normal);
  EXPECT_EQ(a.h.positions, b.h.positions);
  EXPECT_EQ(a.non_normal, b.non_normal);
}

}  // namespace
}  // namespace nmc
