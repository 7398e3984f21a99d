// point_triangle.h — exact closest point of a triangle to a point, in double.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998), which needs the point-to-surface distance;
// the region walk is the classic one of Ericson, "Real-Time Collision
// Detection" (2005), §5.1.5.
#pragma once

#include <cstdint>

#include "nmc/mesh.h"

namespace nmc::detail {

// Which feature of the triangle (a, b, c) holds the closest point: the seven
// Voronoi regions of a triangle.
enum class TriangleRegion : std::uint8_t { Face, EdgeAB, EdgeBC, EdgeCA, VertexA, VertexB, VertexC };

struct PointTriangleResult {
  double squared_distance = 0;
  Vec3d closest;
  TriangleRegion region = TriangleRegion::Face;
};

// The point of the closed triangle (a, b, c) nearest to p. A degenerate
// triangle (collinear or repeated corners: zero cross product) is the union
// of its three edges, so the answer is the nearest of the three segments.
// Known limitation: for a non-degenerate sliver the region signs carry the
// rounding of products of dot products, so a point within ~1e-16·|edge|² of a
// region boundary may be assigned to the neighbouring region; the distance is
// then off by at most that much.
PointTriangleResult closest_point_on_triangle(Vec3d p, Vec3d a, Vec3d b, Vec3d c);

// The squared distance only (the hot path of the metric: no closest point).
double point_triangle_squared_distance(Vec3d p, Vec3d a, Vec3d b, Vec3d c);

// The point of the segment [a, b] nearest to p (a point when a == b);
// `t` in [0, 1] is its parameter along a→b.
double point_segment_squared_distance(Vec3d p, Vec3d a, Vec3d b, double* t = nullptr);

}  // namespace nmc::detail
