// Boundary edges of a triangle soup: an undirected edge used by exactly one
// triangle.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nmc/mesh.h"

namespace nmc {

// Per triangle, bit k set when its edge k (corner k to corner k+1) is a
// boundary edge. Deterministic (a sort of the edge keys, no hashing).
std::vector<std::uint8_t> boundary_edge_mask(std::span<const Triangle> triangles);

}  // namespace nmc
