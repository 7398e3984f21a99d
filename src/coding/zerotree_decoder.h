// Zerotree decoder: runs the shared SPIHT schedule (zerotree_shared.h) on a
// payload prefix and turns the decoded estimates into coefficients. Safe on
// untrusted bytes: the work is bounded by the bytes (every symbol costs at
// least 0.011 bits) and the number of tree nodes by the declared budget.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "coding/reconstruct.h"
#include "coding/zerotree_shared.h"

namespace nmc::detail {

struct ZerotreeDecoded {
  ZerotreeState state;
  RunResult result = RunResult::Complete;
  std::uint64_t bytes_used = 0;
  int planes_completed = 0;
  double part_bytes[4] = {0, 0, 0, 0};  // base positions, N, T1, T2 (ideal code lengths)
};

// `complete`: the payload is whole (zeros may be read past its end).
ZerotreeDecoded decode_zerotree(const ZerotreeLayout& layout, std::span<const std::uint8_t> payload, bool complete,
                                std::uint64_t node_budget, bool tally);

// Dequantization. Quantized detail of edge level j: q = round(c · w_j / step).
// collect_values() gives the node list of reconstruct.h (key order, with the
// ancestors of the coded nodes).
std::vector<NodeValue> collect_values(const ZerotreeState& state, double step, bool weighting, bool tangent_weighting);
std::vector<Vec3d> collect_base(const ZerotreeState& state, Vec3d bbox_min, double step);

}  // namespace nmc::detail
