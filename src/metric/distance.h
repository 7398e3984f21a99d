// distance.h — exact point-to-surface distances through a BVH, and the
// one-sided METRO statistics over a sample set.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "metric/surface_sampling.h"
#include "nmc/mesh.h"
#include "nmc/metric.h"
#include "nmc/status.h"

namespace nmc::detail {

// Nearest-triangle queries on one mesh. The BVH is Embree's (float boxes);
// every candidate triangle is measured by point_triangle in double, so the
// answer is the exact double-precision distance to the nearest triangle.
//
// \pre coordinates are scaled so that |x|, |y|, |z| <= 1 (the facade scales
// by a power of two, which is exact): the float boxes then carry an absolute
// error below 2^-24, and the query radius handed to Embree is inflated by
// kRadiusMargin so that rounding never culls the true nearest triangle.
class NearestTriangleQuery {
 public:
  // 64 float ulps of 1.0: covers the rounding of the corners and of the
  // query point to float (≤ 2^-24 each) and of Embree's float sphere–box
  // test, with room to spare; it only costs a few more boxes visited.
  static constexpr double kRadiusMargin = 0x1.0p-18;

  // InvalidMesh when Embree rejects the mesh; ResourceLimit when it runs
  // out of memory. The query keeps its own copy of the triangles.
  static Result<std::unique_ptr<NearestTriangleQuery>> build(const TriangleMesh& mesh, unsigned threads);
  ~NearestTriangleQuery();
  NearestTriangleQuery(const NearestTriangleQuery&) = delete;
  NearestTriangleQuery& operator=(const NearestTriangleQuery&) = delete;

  // Squared distance from p to the surface. `hint` names a triangle in the
  // query's own (spatially sorted) numbering, any value allowed (out of
  // range: none): its distance seeds the search radius. On return it names
  // the nearest triangle, the best hint for a nearby next query. The answer
  // does not depend on the hint. Thread-safe for concurrent calls with
  // distinct hints.
  double squared_distance(Vec3d p, std::uint32_t& hint) const;
  // The nearest surface point itself (the same search; p itself for an
  // empty mesh). Where several triangles are equally near, which one's point
  // is returned may depend on the hint.
  Vec3d closest_point(Vec3d p, std::uint32_t& hint) const;
  // The mesh's own index of the triangle a hint names (as a query leaves it),
  // or kNoTriangle for a hint out of range.
  static constexpr std::uint32_t kNoTriangle = 0xffffffffu;
  std::uint32_t mesh_triangle(std::uint32_t hint) const;

 private:
  struct Impl;
  explicit NearestTriangleQuery(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// For each face of `from`, 1 when `to` has a triangle with the same three
// corner positions (in any order and orientation), else 0. A face sample
// lies on such a triangle mathematically, so its distance is exactly 0,
// whereas measuring it would give the rounding of the sample point
// (~1e-17): without this, d(A, A) would not be 0 and its PSNR not +inf.
std::vector<std::uint8_t> faces_shared_with(const TriangleMesh& from, const TriangleMesh& to);

// The one-sided statistics of the distances from the METRO samples of
// `from` to the surface of `to`, with `threads` workers; distances are
// multiplied by `unscale` (the inverse of the facade's power-of-two scale, so
// exactly). The chunk sums are combined in chunk order, so the result does
// not depend on `threads`. \pre as NearestTriangleQuery; `from` has a face
// of positive area.
Result<OneSidedError> one_sided_distance(const TriangleMesh& from, const TriangleMesh& to,
                                         std::size_t requested_samples, std::uint64_t seed, unsigned threads,
                                         double unscale);

}  // namespace nmc::detail
