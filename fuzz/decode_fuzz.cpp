// libFuzzer target: the .nmc decoder (decode() and inspect()) on raw bytes.
// Links only the decoder side (nmc_coding_decoder): no encoder, remesher,
// metric or forward-transform code. Limits keep each input fast: a small
// face budget, and the default flatness pass.
#include <cstddef>
#include <cstdint>
#include <span>

#include "nmc/codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  nmc::DecodeOptions options;
  options.max_faces = std::uint64_t{1} << 16;
  nmc::Result<nmc::DecodedMesh> decoded = nmc::decode(bytes, options);
  if (decoded.ok()) {
    for (const nmc::Triangle& t : decoded->mesh.triangles)
      for (std::uint32_t v : t)
        if (v >= decoded->mesh.positions.size()) __builtin_trap();
    if (decoded->bytes_used > size) __builtin_trap();
  }
  (void)nmc::inspect(bytes);
  return 0;
}
