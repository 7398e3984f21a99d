// Internal decoder-side pieces of the codec facade, shared with the encoder
// (which predicts the decoder's output for the closed loop).
#pragma once

#include <span>
#include <vector>

#include "coding/container_shared.h"
#include "coding/reconstruct.h"
#include "coding/zerotree_shared.h"
#include "nmc/codec.h"

namespace nmc::detail {

// The zerotree layout of a stream on its decoded base.
Result<ZerotreeLayout> layout_for(const NmcHeader& header, const TriangleMesh& base_connectivity);

// The mesh a decoder outputs for these decoded coefficients and base points.
Result<Reconstruction> reconstruct_stream(const NmcHeader& header, const TriangleMesh& base_connectivity,
                                          std::vector<NodeValue> values, std::vector<Vec3d> base_positions,
                                          const DecodeOptions& options);

}  // namespace nmc::detail
