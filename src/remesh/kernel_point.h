// The best place for a vertex whose faces turn over: the point of a plane
// that maximizes the smallest signed area of the vertex's faces, as in
// optimization-based mesh untangling.
//
// This work is based on: Freitag, Plassmann, "Local optimization-based
// simplicial mesh untangling and improvement" (2000) — a vertex moves to the
// solution of a linear program: maximize t subject to every incident
// element's signed area (affine in the vertex's position) being at least t.
#pragma once

#include <optional>
#include <span>

#include "nmc/mesh.h"

namespace nmc {

// A face (x, a, b) around the moving vertex x, its area measured along
// `normal` (unit): ½ normal·((a − x) × (b − x)).
struct KernelFace {
  Vec3d a, b, normal;
};

// The point x = center + s·u1 + t·u2 of the plane through `center`
// orthogonal to `plane_normal` (unit) where min over `faces` of the signed
// area is largest. In the plane each area is affine in (s, t), so the
// maximum is where three of them are equal (or, if the minimum is
// unbounded, nowhere): every triple is tried, O(n^4) for n faces, which is
// meant for one vertex's ring. nullopt if no triple has a solution (fewer
// than three faces, or all parallel). `min_area` receives the smallest area
// there.
std::optional<Vec3d> max_min_area_point(Vec3d center, Vec3d plane_normal, std::span<const KernelFace> faces,
                                        double* min_area = nullptr);

}  // namespace nmc
