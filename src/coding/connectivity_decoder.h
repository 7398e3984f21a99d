// Base-mesh connectivity decoder (scheme in connectivity_shared.h). Safe on
// untrusted bytes: every count is bounded by the declared totals, every
// vertex reference is range-checked, and a truncated section is an error.
#pragma once

#include <cstdint>
#include <span>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc::detail {

// The triangles (positions sized to `vertices`, zero) in decoding order.
// CorruptStream unless exactly `vertices` vertices and `faces` faces decode.
Result<TriangleMesh> decode_connectivity(std::span<const std::uint8_t> bytes, std::uint32_t vertices,
                                         std::uint32_t faces);

}  // namespace nmc::detail
