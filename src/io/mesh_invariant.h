// SPDX-License-Identifier: MIT
// mesh_invariant.h — the invariant every reader guarantees (nmc/mesh.h): each
// index < positions.size() and every coordinate finite. Used by the writers
// (to refuse meshes they would serialize into unreadable files), the tests
// and the fuzz targets.
#pragma once

#include <cmath>
#include <cstddef>

#include "nmc/mesh.h"

namespace nmc::detail {

inline bool satisfies_reader_invariant(const TriangleMesh& mesh) {
  for (const Vec3d& p : mesh.positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  }
  const std::size_t n = mesh.positions.size();
  for (const Triangle& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) return false;
  }
  return true;
}

}  // namespace nmc::detail
