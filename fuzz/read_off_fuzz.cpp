// SPDX-License-Identifier: MIT
// read_off_fuzz.cpp — libFuzzer target for the OFF reader: any bytes must
// give an error Status or a mesh that satisfies the reader invariant (every
// index < positions.size(), every coordinate finite); never a crash, a hang
// or an allocation beyond a small multiple of the input size. An accepted
// mesh must also survive serialize -> parse unchanged (bit-exact).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/mesh_invariant.h"
#include "nmc/io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nmc::Result<nmc::TriangleMesh> mesh = nmc::parse_mesh({data, size}, nmc::MeshFormat::Off);
  if (mesh.ok()) {
    if (!nmc::detail::satisfies_reader_invariant(*mesh)) std::abort();
    const nmc::Result<std::string> bytes = nmc::serialize_mesh(*mesh, nmc::MeshFormat::Off);
    if (!bytes.ok()) std::abort();
    const nmc::Result<nmc::TriangleMesh> back = nmc::parse_mesh(
        {reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size()}, nmc::MeshFormat::Off);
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
  } else if (mesh.status().code() == nmc::StatusCode::Internal || mesh.status().message().empty()) {
    std::abort();  // every rejection must be a diagnosed, expected error
  }
  return 0;
}
