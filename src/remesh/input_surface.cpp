// See input_surface.h.
#include "remesh/input_surface.h"

#include <algorithm>
#include <cmath>

namespace nmc {

Result<InputSurface> InputSurface::build(const TriangleMesh& mesh, unsigned threads) {
  InputSurface out;
  out.mesh_ = &mesh;
  double extent = 0;
  for (const Vec3d& p : mesh.positions) extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  out.scale_ = extent > 0 ? std::ldexp(1.0, -std::ilogb(extent) - 1) : 1.0;
  TriangleMesh scaled = mesh;
  for (Vec3d& p : scaled.positions) p = out.scale_ * p;
  NMC_ASSIGN_OR_RETURN(out.query_, detail::NearestTriangleQuery::build(scaled, threads));
  out.vertex_normal_.assign(mesh.positions.size(), Vec3d{0, 0, 0});
  for (const Triangle& t : mesh.triangles) {
    const Vec3d m = cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (std::uint32_t k : t) out.vertex_normal_[k] += m;
  }
  return out;
}

double InputSurface::distance(Vec3d p, std::uint32_t& hint) const {
  return std::sqrt(query_->squared_distance(scale_ * p, hint)) / scale_;
}

Vec3d InputSurface::closest_point(Vec3d p, std::uint32_t& hint) const {
  return query_->closest_point(scale_ * p, hint) / scale_;
}

Vec3d InputSurface::smoothed_normal(Vec3d p, std::uint32_t& hint) const {
  const Vec3d q = closest_point(p, hint);
  const std::uint32_t tri = query_->mesh_triangle(hint);
  if (tri == detail::NearestTriangleQuery::kNoTriangle) return Vec3d{0, 0, 0};
  const Triangle& u = mesh_->triangles[tri];
  const Vec3d p0 = mesh_->positions[u[0]], p1 = mesh_->positions[u[1]], p2 = mesh_->positions[u[2]];
  // Barycentric weights of q (on the triangle) by unsigned sub-areas.
  const double w0 = norm(cross(p1 - q, p2 - q)), w1 = norm(cross(p2 - q, p0 - q)), w2 = norm(cross(p0 - q, p1 - q));
  return w0 * vertex_normal_[u[0]] + w1 * vertex_normal_[u[1]] + w2 * vertex_normal_[u[2]];
}

std::optional<Vec3d> InputSurface::line_hit_near(Vec3d origin, Vec3d direction, Vec3d start, double tolerance) const {
  Vec3d x = start;
  std::uint32_t hint = kNoTriangle;  // no hint
  for (int step = 0; step <= kLineHitSteps; ++step) {
    const Vec3d q = closest_point(x, hint);
    if (norm(q - x) <= tolerance) return x;
    if (step == kLineHitSteps) break;
    const std::uint32_t tri = query_->mesh_triangle(hint);
    if (tri == detail::NearestTriangleQuery::kNoTriangle) break;
    const Triangle& u = mesh_->triangles[tri];
    const Vec3d p0 = mesh_->positions[u[0]];
    const Vec3d m = cross(mesh_->positions[u[1]] - p0, mesh_->positions[u[2]] - p0);
    const double along = dot(m, direction);
    if (!(std::abs(along) > 1e-12 * norm(m) * norm(direction))) break;
    x = origin + (dot(m, p0 - origin) / along) * direction;
  }
  return std::nullopt;
}

}  // namespace nmc
