// Tests of the public METRO metric (nmc/metric.h) on shapes with known
// answers: offset planes, concentric spheres, a V against its hull, a mesh
// against itself; plus determinism, validation and unreferenced vertices.
#include "nmc/metric.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "nmc/generate.h"
#include "nmc/io.h"
#include "support/test_support.h"

namespace nmc {
namespace {

TriangleMesh translated(TriangleMesh m, Vec3d t) {
  for (Vec3d& p : m.positions) p += t;
  return m;
}

TriangleMesh scaled(TriangleMesh m, double s) {
  for (Vec3d& p : m.positions) p *= s;
  return m;
}

MetricOptions with_samples(std::size_t n, unsigned threads = 0) {
  MetricOptions o;
  o.samples = n;
  o.threads = threads;
  return o;
}

void expect_identical(const ErrorReport& x, const ErrorReport& y) {
  EXPECT_EQ(x.a_to_b.samples, y.a_to_b.samples);
  EXPECT_EQ(x.b_to_a.samples, y.b_to_a.samples);
  EXPECT_EQ(x.a_to_b.mean, y.a_to_b.mean);
  EXPECT_EQ(x.a_to_b.rms, y.a_to_b.rms);
  EXPECT_EQ(x.a_to_b.max, y.a_to_b.max);
  EXPECT_EQ(x.b_to_a.mean, y.b_to_a.mean);
  EXPECT_EQ(x.b_to_a.rms, y.b_to_a.rms);
  EXPECT_EQ(x.b_to_a.max, y.b_to_a.max);
  EXPECT_EQ(x.diag, y.diag);
  EXPECT_EQ(x.mean, y.mean);
  EXPECT_EQ(x.rms, y.rms);
  EXPECT_EQ(x.max, y.max);
}

TEST(Metric, PlaneOffsetAlongItsNormalGivesTheOffset) {
  const double size = 2.0;
  const TriangleMesh a = make_plane_grid(10, size);
  for (double t : {0.1, -0.3, 1e-6}) {
    SCOPED_TRACE(t);
    const TriangleMesh b = translated(a, {0, 0, t});
    Result<ErrorReport> r = measure_error(a, b, with_samples(50'000));
    ASSERT_TRUE(r.ok()) << r.status().message();
    // Every sample is straight above/below a point of the other grid, so
    // every distance is |t| up to the rounding of a few operations on
    // numbers of size ≤ size: 1e-12·size is a loose bound on that.
    const double tol = 1e-12 * size;
    for (const OneSidedError* e : {&r->a_to_b, &r->b_to_a}) {
      EXPECT_EQ(e->samples, 50'000u + 121u);  // face points + the 11 x 11 grid vertices
      EXPECT_NEAR(e->mean, std::fabs(t), tol);
      EXPECT_NEAR(e->rms, std::fabs(t), tol);
      EXPECT_NEAR(e->max, std::fabs(t), tol);
    }
    EXPECT_NEAR(r->diag, size * std::sqrt(2.0), 1e-15 * size);
    EXPECT_NEAR(r->psnr_db(), 20 * std::log10(size * std::sqrt(2.0) / std::fabs(t)), 1e-9);
  }
}

// The largest circumradius of the faces of a mesh whose vertices lie on a
// sphere: each face lies in its circumdisk, whose points are at distance
// ≥ sqrt(r² − ρ²) from the centre, so the faceted sphere lies in the shell
// [r − s, r] with the sagitta s = r − sqrt(r² − ρ²).
double max_sagitta(const TriangleMesh& m, double r) {
  double rho_max = 0;
  for (const Triangle& t : m.triangles) {
    const Vec3d a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const double la = norm(b - c), lb = norm(c - a), lc = norm(a - b);
    const double area2 = norm(cross(b - a, c - a));  // twice the area
    rho_max = std::max(rho_max, la * lb * lc / (2 * area2));
  }
  return r - std::sqrt(r * r - rho_max * rho_max);
}

TEST(Metric, ConcentricSpheresAreTheRadiusDifferenceApart) {
  const double r = 1.0, delta = 0.05;
  const TriangleMesh inner = make_icosphere(4, r);
  const TriangleMesh outer = make_icosphere(4, r + delta);
  const double s1 = max_sagitta(inner, r), s2 = max_sagitta(outer, r + delta);
  ASSERT_LT(s1, 2e-3);  // icosphere(4) is fine enough for the bound to mean something
  Result<ErrorReport> rep = measure_error(inner, outer, with_samples(100'000));
  ASSERT_TRUE(rep.ok()) << rep.status().message();
  // Inner in the shell [r − s1, r], outer in [r + δ − s2, r + δ]: any
  // distance between them (radial projection for the upper end) lies in
  // [δ − s2, δ + s1]; so do the mean, the RMS and the max of each direction.
  for (const OneSidedError* e : {&rep->a_to_b, &rep->b_to_a}) {
    for (double v : {e->mean, e->rms, e->max}) {
      EXPECT_GE(v, delta - s2);
      EXPECT_LE(v, delta + s1);
    }
  }
}

TEST(Metric, MeshAgainstItselfIsExactlyZero) {
  const TriangleMesh a = make_icosphere(3);
  Result<ErrorReport> r = measure_error(a, a, with_samples(20'000));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->mean, 0.0);
  EXPECT_EQ(r->rms, 0.0);
  EXPECT_EQ(r->max, 0.0);
  EXPECT_EQ(r->psnr_db(), std::numeric_limits<double>::infinity());

  // The same surface with the vertices renumbered and every face flipped.
  TriangleMesh b;
  const std::size_t n = a.positions.size();
  b.positions.resize(n);
  for (std::size_t v = 0; v < n; ++v) b.positions[n - 1 - v] = a.positions[v];
  for (const Triangle& t : a.triangles) {
    b.triangles.push_back({static_cast<std::uint32_t>(n - 1 - t[0]), static_cast<std::uint32_t>(n - 1 - t[2]),
                           static_cast<std::uint32_t>(n - 1 - t[1])});
  }
  std::reverse(b.triangles.begin(), b.triangles.end());
  r = measure_error(a, b, with_samples(20'000));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->max, 0.0);
  EXPECT_EQ(r->psnr_db(), std::numeric_limits<double>::infinity());
}

// A "V" (two planar arms z = |x|, x in [−1, 1], y in [0, 1]) and the top of
// its convex hull (the square z = 1). From the top, the distance to the V is
// (1 − |x|)/√2: largest, 1/√2, along x = 0, where the top has no vertex.
struct VAndHull {
  TriangleMesh v, top;
};

VAndHull v_and_hull() {
  VAndHull s;
  s.v.positions = {{-1, 0, 1}, {-1, 1, 1}, {0, 0, 0}, {0, 1, 0}, {1, 0, 1}, {1, 1, 1}};
  s.v.triangles = {{0, 2, 3}, {0, 3, 1}, {2, 4, 5}, {2, 5, 3}};
  s.top.positions = {{-1, 0, 1}, {1, 0, 1}, {1, 1, 1}, {-1, 1, 1}};
  s.top.triangles = {{0, 1, 2}, {0, 2, 3}};
  return s;
}

TEST(Metric, MaximumAwayFromEveryVertexIsFound) {
  const VAndHull s = v_and_hull();
  // The 4 corners lie on the V (distance 0): vertex-only Hausdorff would
  // report 0; the face points find the maximum in the middle.
  Result<OneSidedError> e = measure_one_sided(s.top, s.v, with_samples(100'000));
  ASSERT_TRUE(e.ok()) << e.status().message();
  // Sampling tolerance: d has slope 1/√2 in x, and 100K samples over an
  // area of 2 leave a gap in x far below 1e-3 around x = 0.
  EXPECT_LE(e->max, 1 / std::sqrt(2.0) + 1e-12);
  EXPECT_GE(e->max, 1 / std::sqrt(2.0) - 1e-3);

  // The other way the maximum is 1, at the crease; symmetric = the larger.
  Result<ErrorReport> r = measure_error(s.v, s.top, with_samples(100'000));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->a_to_b.max, 1.0, 1e-15);
  EXPECT_EQ(r->b_to_a.max, e->max);  // the same samples, seed and frame
  EXPECT_EQ(r->max, r->a_to_b.max);
}

TEST(Metric, EstimatesConvergeToTheAnalyticValues) {
  // Top → V: d = (1 − |x|)/√2 with x uniform, so E[d] = 1/(2√2) and
  // E[d²] = 1/6. The 4 corner samples (d = 0) count for the maximum only, so
  // the estimates are unbiased. Var d = 1/6 − 1/8 = 1/24 gives σ_mean =
  // 0.204/√N; Var d² = 1/20 − 1/36 = 1/45 gives σ_rms ≈ 0.149/(2·0.408)/√N =
  // 0.183/√N. Allow 5σ.
  const VAndHull s = v_and_hull();
  for (std::size_t n : {1'000u, 10'000u, 100'000u}) {
    SCOPED_TRACE(n);
    Result<OneSidedError> e = measure_one_sided(s.top, s.v, with_samples(n));
    ASSERT_TRUE(e.ok());
    const double root_n = std::sqrt(static_cast<double>(n));
    EXPECT_NEAR(e->mean, 1 / (2 * std::sqrt(2.0)), 5 * 0.204 / root_n);
    EXPECT_NEAR(e->rms, 1 / std::sqrt(6.0), 5 * 0.183 / root_n);
  }
}

TEST(Metric, DeterministicForASeedAndIndependentOfThreads) {
  const TriangleMesh a = make_icosphere(3);
  const TriangleMesh b = translated(make_icosphere(2, 1.1), {0.05, 0, 0});
  MetricOptions o = with_samples(30'000, 1);
  o.seed = 42;
  Result<ErrorReport> r1 = measure_error(a, b, o);
  Result<ErrorReport> r1_again = measure_error(a, b, o);
  o.threads = 2;
  Result<ErrorReport> r2 = measure_error(a, b, o);
  o.threads = 3;
  Result<ErrorReport> r3 = measure_error(a, b, o);
  ASSERT_TRUE(r1.ok() && r1_again.ok() && r2.ok() && r3.ok());
  expect_identical(*r1, *r1_again);
  expect_identical(*r1, *r2);
  expect_identical(*r1, *r3);
  o.seed = 43;
  Result<ErrorReport> other = measure_error(a, b, o);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(other->a_to_b.mean, r1->a_to_b.mean);
  // Another seed is another estimate of the same figure (σ ~ 1e-4 here).
  EXPECT_NEAR(other->a_to_b.rms, r1->a_to_b.rms, 2e-3);
}

TEST(Metric, SymmetricFiguresAreSymmetricAndOneSidedMatches) {
  const TriangleMesh a = make_icosphere(3);
  const TriangleMesh b = scaled(make_torus(24, 12), 0.9);
  Result<ErrorReport> ab = measure_error(a, b, with_samples(20'000));
  Result<ErrorReport> ba = measure_error(b, a, with_samples(20'000));
  Result<OneSidedError> one = measure_one_sided(a, b, with_samples(20'000));
  ASSERT_TRUE(ab.ok() && ba.ok() && one.ok());
  EXPECT_EQ(ab->max, ba->max);
  EXPECT_EQ(ab->rms, ba->rms);
  EXPECT_EQ(ab->mean, ba->mean);
  EXPECT_EQ(ab->a_to_b.rms, ba->b_to_a.rms);
  EXPECT_EQ(one->rms, ab->a_to_b.rms);
  EXPECT_EQ(one->max, ab->a_to_b.max);
}

TEST(Metric, ScalingByAPowerOfTwoScalesExactly) {
  const TriangleMesh a = make_icosphere(2);
  const TriangleMesh b = translated(make_icosphere(2, 1.2), {0.1, 0.2, 0});
  Result<ErrorReport> r = measure_error(a, b, with_samples(10'000));
  Result<ErrorReport> r8 = measure_error(scaled(a, 8), scaled(b, 8), with_samples(10'000));
  Result<ErrorReport> r3 = measure_error(scaled(a, 3), scaled(b, 3), with_samples(10'000));
  ASSERT_TRUE(r.ok() && r8.ok() && r3.ok());
  EXPECT_EQ(8 * r->rms, r8->rms);
  EXPECT_EQ(8 * r->max, r8->max);
  EXPECT_EQ(r->psnr_db(), r8->psnr_db());
  // Scaling by 3 rounds every coordinate: relative agreement to ~1e-15,
  // checked at 1e-12.
  EXPECT_NEAR(r3->rms, 3 * r->rms, 1e-12 * r3->rms);
  EXPECT_NEAR(r3->max, 3 * r->max, 1e-12 * r3->max);
}

TEST(Metric, UnreferencedVerticesAreIgnored) {
  const TriangleMesh a = make_icosphere(2);
  const TriangleMesh b = translated(make_icosphere(2, 1.1), {0.05, 0, 0});
  Result<ErrorReport> plain = measure_error(a, b, with_samples(10'000));
  ASSERT_TRUE(plain.ok());
  // Far-away and even non-finite vertices no face uses, before and after.
  auto padded = [](const TriangleMesh& m) {
    TriangleMesh p;
    p.positions.push_back({1e6, -1e6, 1e6});
    p.positions.push_back({std::numeric_limits<double>::quiet_NaN(), 0, 0});
    p.positions.insert(p.positions.end(), m.positions.begin(), m.positions.end());
    p.positions.push_back({-1e9, 1e9, 0});
    for (const Triangle& t : m.triangles) p.triangles.push_back({t[0] + 2, t[1] + 2, t[2] + 2});
    return p;
  };
  Result<ErrorReport> with_extra = measure_error(padded(a), padded(b), with_samples(10'000));
  ASSERT_TRUE(with_extra.ok()) << with_extra.status().message();
  expect_identical(*plain, *with_extra);
  EXPECT_EQ(with_extra->a_to_b.samples, plain->a_to_b.samples);
}

TEST(Metric, EveryReferencedVertexIsSampledBesideTheFacePoints) {
  const TriangleMesh a = make_icosphere(3);  // 642 vertices
  Result<OneSidedError> e = measure_one_sided(a, a, with_samples(10));
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->samples, 642u + 10u);
}

// The mean and the RMS do not depend on how the vertices weigh against the
// face points: a remesh-like surface whose vertices lie on the reference
// (an icosphere's vertices on the unit sphere, against a finer icosphere)
// measures the same RMS from 2K to 200K face points, within the sampling
// error; with the vertices in the average it would rise with the count.
TEST(Metric, RmsDoesNotDependOnTheVertexShareOfTheSamples) {
  const TriangleMesh fine = make_icosphere(6), coarse = make_icosphere(3);  // 40,962 and 642 vertices
  Result<OneSidedError> few = measure_one_sided(coarse, fine, with_samples(2'000));
  Result<OneSidedError> many = measure_one_sided(coarse, fine, with_samples(200'000));
  ASSERT_TRUE(few.ok() && many.ok());
  // The chord sagitta of a level-3 icosphere is ~0.6 % of its radius; 2K
  // samples of d² estimate its mean within a few percent.
  EXPECT_NEAR(few->rms / many->rms, 1.0, 0.05);
}

TEST(Metric, InvalidOptionsAreRejected) {
  const TriangleMesh a = make_icosphere(1);
  MetricOptions o;
  o.samples = 0;
  EXPECT_EQ(o.validate().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(measure_error(a, a, o).status().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(measure_one_sided(a, a, o).status().code(), StatusCode::InvalidArgument);
  o.samples = 10;
  o.threads = 100'000;
  EXPECT_EQ(measure_error(a, a, o).status().code(), StatusCode::InvalidArgument);
  EXPECT_TRUE(MetricOptions{}.validate().ok());
}

TEST(Metric, UnsuitableMeshesAreRejected) {
  const TriangleMesh good = make_icosphere(1);
  TriangleMesh no_faces;
  no_faces.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(measure_error(no_faces, good).status().code(), StatusCode::InvalidMesh);
  EXPECT_EQ(measure_error(good, no_faces).status().code(), StatusCode::InvalidMesh);
  EXPECT_EQ(measure_error(TriangleMesh{}, good).status().code(), StatusCode::InvalidMesh);

  TriangleMesh flat = no_faces;  // only zero-area faces
  flat.positions.push_back({2, 0, 0});
  flat.triangles = {{0, 1, 3}, {1, 1, 2}};
  EXPECT_EQ(measure_error(flat, good).status().code(), StatusCode::InvalidMesh);

  TriangleMesh bad_index = good;
  bad_index.triangles[3][1] = static_cast<std::uint32_t>(bad_index.positions.size());
  Status s = measure_error(good, bad_index).status();
  EXPECT_EQ(s.code(), StatusCode::InvalidMesh);
  EXPECT_NE(s.message().find("out of range"), std::string::npos) << s.message();

  TriangleMesh nan = good;
  nan.positions[5].y = std::numeric_limits<double>::infinity();
  EXPECT_EQ(measure_one_sided(nan, good).status().code(), StatusCode::InvalidMesh);
}

TEST(Metric, ZeroAreaFacesInAValidMeshAreHarmless) {
  // A degenerate face added to each mesh changes nothing it is never
  // sampled, and as a target it is a segment lying on the surface anyway.
  const TriangleMesh a = make_icosphere(2);
  const TriangleMesh b = translated(make_icosphere(2, 1.1), {0.05, 0, 0});
  Result<ErrorReport> plain = measure_error(a, b, with_samples(10'000));
  TriangleMesh a2 = a, b2 = b;
  a2.triangles.push_back({0, 0, 1});
  b2.triangles.push_back({2, 2, 2});
  Result<ErrorReport> degenerate = measure_error(a2, b2, with_samples(10'000));
  ASSERT_TRUE(plain.ok() && degenerate.ok());
  EXPECT_EQ(plain->rms, degenerate->rms);
  EXPECT_EQ(plain->max, degenerate->max);
}

TEST(Metric, SharedMeshBunnyAgainstItselfAndItsTranslate) {
  NMC_REQUIRE_SHARED_MESHES();
  Result<TriangleMesh> bunny = read_mesh(test::shared_mesh_path("bunny.off"));
  ASSERT_TRUE(bunny.ok()) << bunny.status().message();
  Result<ErrorReport> self = measure_error(*bunny, *bunny, with_samples(100'000));
  ASSERT_TRUE(self.ok()) << self.status().message();
  EXPECT_EQ(self->max, 0.0);
  EXPECT_EQ(self->a_to_b.samples, 100'000u + 34'834u);
  // The diagonal is that of the 34,834 referenced vertices (MANIFEST: 0.250247).
  EXPECT_NEAR(self->diag, 0.250247, 1e-6);
  // A translate by t is at most |t| away (each point has its image at |t|).
  const double t = 1e-3;
  Result<ErrorReport> moved = measure_error(*bunny, translated(*bunny, {t, 0, 0}), with_samples(100'000));
  ASSERT_TRUE(moved.ok());
  EXPECT_LE(moved->max, t * (1 + 1e-12));
  EXPECT_GT(moved->rms, 0.1 * t);
}

}  // namespace
}  // namespace nmc
