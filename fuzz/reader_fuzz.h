// SPDX-License-Identifier: MIT
// reader_fuzz.h — the body of the three reader fuzz targets: any bytes must
// give an error Status or a mesh that satisfies the reader invariant (every
// index < positions.size(), every coordinate finite); never a crash, a hang
// or an allocation beyond a small multiple of the input size. An accepted
// mesh must also survive serialize -> parse unchanged (bit-exact).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/mesh_invariant.h"
#include "nmc/io.h"

namespace nmc::fuzz {

// Aborts (a libFuzzer finding) on any broken promise; returns 0 otherwise.
inline int fuzz_reader(const std::uint8_t* data, std::size_t size, MeshFormat format) {
  const Result<TriangleMesh> mesh = parse_mesh({data, size}, format);
  if (mesh.ok()) {
    if (!detail::satisfies_reader_invariant(*mesh)) std::abort();
    const Result<std::string> bytes = serialize_mesh(*mesh, format);
    if (!bytes.ok()) std::abort();
    const Result<TriangleMesh> back =
        parse_mesh({reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size()}, format);
    if (!back.ok() || back->triangles != mesh->triangles || back->positions.size() != mesh->positions.size()) {
      std::abort();
    }
    for (std::size_t v = 0; v < mesh->positions.size(); ++v) {
      for (int axis = 0; axis < 3; ++axis) {
        if (std::bit_cast<std::uint64_t>(back->positions[v][axis]) !=
            std::bit_cast<std::uint64_t>(mesh->positions[v][axis])) {
          std::abort();
        }
      }
    }
  } else if (mesh.status().code() == StatusCode::Internal || mesh.status().message().empty()) {
    std::abort();  // every rejection must be a diagnosed, expected error
  }
  return 0;
}

}  // namespace nmc::fuzz
