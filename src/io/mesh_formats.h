// SPDX-License-Identifier: MIT
// mesh_formats.h — the per-format readers and writers behind nmc/io.h.
//
// The public facade (io.cpp) owns size limits, exception catching and path
// prefixes; these functions only translate bytes <-> TriangleMesh.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc::detail {

// Readers: safe on untrusted input, but may throw std::bad_alloc (the facade
// catches it). Every returned mesh satisfies the reader invariant.
Result<TriangleMesh> parse_ply(std::span<const std::uint8_t> bytes);
Result<TriangleMesh> parse_obj(std::span<const std::uint8_t> bytes);
Result<TriangleMesh> parse_off(std::span<const std::uint8_t> bytes);

// Writers: \pre the mesh satisfies the reader invariant (the facade checks).
std::string serialize_ply(const TriangleMesh& mesh, bool ascii);
std::string serialize_obj(const TriangleMesh& mesh);
std::string serialize_off(const TriangleMesh& mesh);

}  // namespace nmc::detail
