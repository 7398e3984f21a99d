// The remesher's view of its input surface: nearest-point queries in the
// input's own coordinates, and the input's smoothed normal at a nearest
// point. One piece of code for the refinement (Remesher), the normal fit and
// the flipped-face count, which all ask the same questions of the input.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "metric/distance.h"
#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc {

class InputSurface {
 public:
  // NearestTriangleQuery wants coordinates within [-1, 1]: the input is
  // scaled by a power of two (exact) and every answer scaled back. \pre
  // `mesh` outlives the InputSurface. Errors as NearestTriangleQuery::build.
  static Result<InputSurface> build(const TriangleMesh& mesh, unsigned threads);

  // A hint as NearestTriangleQuery's (any value; kNoIndex: none): it seeds
  // the search and names the nearest triangle on return.
  double distance(Vec3d p, std::uint32_t& hint) const;
  Vec3d closest_point(Vec3d p, std::uint32_t& hint) const;
  // The input's normal at the point nearest p: its area-weighted vertex
  // normals interpolated over the nearest triangle (not normalized; zero
  // where no triangle is found). A scan's own tiny folds do not turn it.
  Vec3d smoothed_normal(Vec3d p, std::uint32_t& hint) const;
  // The remesher's flipped-face test: the triangle abc's normal makes more
  // than 90 degrees with the smoothed normal at the input point nearest its
  // centroid. A zero-area triangle is not turned over.
  bool turned_over(Vec3d a, Vec3d b, Vec3d c, std::uint32_t& hint) const {
    return dot(cross(b - a, c - a), smoothed_normal((a + b + c) / 3.0, hint)) < 0;
  }
  // A point where the line origin + t·direction meets the input, found from
  // `start` (a point of the line): each step goes to the line's crossing
  // with the plane of the input triangle nearest the current point, until
  // the point is within `tolerance` of the input; nullopt if that takes more
  // than kLineHitSteps steps or the line runs parallel to a plane. Which of
  // several crossings it finds depends on `start` (the nearest, usually).
  static constexpr int kLineHitSteps = 8;
  std::optional<Vec3d> line_hit_near(Vec3d origin, Vec3d direction, Vec3d start, double tolerance) const;
  // The input triangle a hint names (after a query), or kNoTriangle.
  static constexpr std::uint32_t kNoTriangle = detail::NearestTriangleQuery::kNoTriangle;
  std::uint32_t triangle(std::uint32_t hint) const { return query_->mesh_triangle(hint); }
  const TriangleMesh& mesh() const { return *mesh_; }

 private:
  InputSurface() = default;
  const TriangleMesh* mesh_ = nullptr;
  std::unique_ptr<detail::NearestTriangleQuery> query_;
  double scale_ = 1.0;
  std::vector<Vec3d> vertex_normal_;  // area-weighted sums of the incident faces' normals
};

}  // namespace nmc
