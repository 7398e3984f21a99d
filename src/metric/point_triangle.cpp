// point_triangle.cpp — exact closest point of a triangle, all seven Voronoi
// regions, in double precision.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998); the region walk follows Ericson,
// "Real-Time Collision Detection" (2005), §5.1.5.
#include "metric/point_triangle.h"

#include <algorithm>

namespace nmc::detail {
namespace {

// The walk tests the vertex regions, then the edge regions, each from dot
// products of the edges with the vectors to p, and falls through to the face.
// In the face region the distance is taken from the plane equation rather
// than from the barycentric closest point: |ap·n|² / |n|² has no cancellation
// in the tangential directions, which keeps the plane-offset case exact to
// the last bits.
template <bool kWantPoint>
PointTriangleResult walk(Vec3d p, Vec3d a, Vec3d b, Vec3d c) {
  PointTriangleResult r;
  const Vec3d ab = b - a, ac = c - a;
  const Vec3d n = cross(ab, ac);
  const double nn = dot(n, n);
  if (!(nn > 0)) {
    // Collinear or repeated corners: the triangle is the union of its edges.
    double t_ab = 0, t_bc = 0, t_ca = 0;
    const double d_ab = point_segment_squared_distance(p, a, b, &t_ab);
    const double d_bc = point_segment_squared_distance(p, b, c, &t_bc);
    const double d_ca = point_segment_squared_distance(p, c, a, &t_ca);
    auto pick = [&](double d, double t, Vec3d s0, Vec3d s1, TriangleRegion r0, TriangleRegion edge, TriangleRegion r1) {
      r.squared_distance = d;
      r.region = t <= 0 ? r0 : (t >= 1 ? r1 : edge);
      if constexpr (kWantPoint) r.closest = s0 + t * (s1 - s0);
    };
    if (d_ab <= d_bc && d_ab <= d_ca) {
      pick(d_ab, t_ab, a, b, TriangleRegion::VertexA, TriangleRegion::EdgeAB, TriangleRegion::VertexB);
    } else if (d_bc <= d_ca) {
      pick(d_bc, t_bc, b, c, TriangleRegion::VertexB, TriangleRegion::EdgeBC, TriangleRegion::VertexC);
    } else {
      pick(d_ca, t_ca, c, a, TriangleRegion::VertexC, TriangleRegion::EdgeCA, TriangleRegion::VertexA);
    }
    return r;
  }

  auto vertex = [&](Vec3d v, TriangleRegion region) {
    r.squared_distance = squared_norm(p - v);
    r.region = region;
    if constexpr (kWantPoint) r.closest = v;
    return r;
  };
  // Edge parameter num / den, den = |edge|² > 0 in exact arithmetic; the
  // guard only matters when an edge is below the rounding of the dot
  // products (|edge| << 1e-16·|p − a|), where any point of the edge will do.
  auto edge = [&](Vec3d s0, Vec3d e, double num, double den, TriangleRegion region) {
    const double t = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
    const Vec3d q = s0 + t * e;
    r.squared_distance = squared_norm(p - q);
    r.region = region;
    if constexpr (kWantPoint) r.closest = q;
    return r;
  };

  const Vec3d ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return vertex(a, TriangleRegion::VertexA);

  const Vec3d bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return vertex(b, TriangleRegion::VertexB);

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return edge(a, ab, d1, d1 - d3, TriangleRegion::EdgeAB);

  const Vec3d cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return vertex(c, TriangleRegion::VertexC);

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return edge(a, ac, d2, d2 - d6, TriangleRegion::EdgeCA);

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return edge(b, c - b, d4 - d3, (d4 - d3) + (d5 - d6), TriangleRegion::EdgeBC);
  }

  const double h = dot(ap, n);
  r.squared_distance = h * h / nn;
  r.region = TriangleRegion::Face;
  if constexpr (kWantPoint) r.closest = p - (h / nn) * n;
  return r;
}

}  // namespace

double point_segment_squared_distance(Vec3d p, Vec3d a, Vec3d b, double* t) {
  const Vec3d ab = b - a;
  const double len2 = dot(ab, ab);
  // A zero-length segment is its endpoint.
  const double s = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  if (t) *t = s;
  return squared_norm(p - (a + s * ab));
}

PointTriangleResult closest_point_on_triangle(Vec3d p, Vec3d a, Vec3d b, Vec3d c) { return walk<true>(p, a, b, c); }

double point_triangle_squared_distance(Vec3d p, Vec3d a, Vec3d b, Vec3d c) {
  return walk<false>(p, a, b, c).squared_distance;
}

}  // namespace nmc::detail
