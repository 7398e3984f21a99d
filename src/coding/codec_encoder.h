// Internal encoder entry point with closed-loop checkpoints (tests, tools).
#pragma once

#include <vector>

#include "mesh/nrm_format.h"
#include "nmc/codec.h"

namespace nmc::detail {

// After each complete bitplane round: the stream prefix a decoder needs for
// it, and the mesh that decoder outputs (with `decode_options`) from exactly
// those bytes. The state includes any later symbol that the same bytes
// already determine.
struct EncoderCheckpoint {
  std::uint64_t stream_bytes = 0;  // header + base + payload prefix
  int plane = 0;
  TriangleMesh mesh;
};

Result<EncodedStream> encode_surface(const SemiRegularSurface& surface, const EncodeOptions& options,
                                     std::vector<EncoderCheckpoint>* checkpoints = nullptr,
                                     const DecodeOptions& decode_options = {});

}  // namespace nmc::detail
