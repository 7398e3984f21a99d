// Zerotree encoder: the encoder's side of the shared SPIHT schedule
// (zerotree_shared.h), over the encoder's actual edge trees.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "coding/reconstruct.h"
#include "coding/zerotree_shared.h"

namespace nmc::detail {

// The encoder's trees: one entry per existing tree node (an odd vertex of
// the encoder's hierarchy), reached from the roots through the potential
// slots; kNoNode where the potential node is a virtual zero.
struct EncoderTree {
  std::vector<std::uint32_t> root_node;                // per root
  std::vector<std::array<std::uint32_t, 4>> children;  // per tree node, by slot
  std::array<std::vector<std::int32_t>, kComponents> q;
  std::array<std::vector<std::uint32_t>, kComponents> max_d, max_l;  // over D(e), over L(e)
  // Fills max_d / max_l bottom-up; `order` lists nodes parents first.
  void compute_maxima(const std::vector<std::uint32_t>& order);
};

struct ZerotreeCheckpoint {
  std::uint64_t bytes = 0;        // payload bytes a decoder needs for this state
  int plane = 0;                  // the last complete round
  int planes_completed = 0;       // complete rounds in that state, as the decoder counts them
  std::vector<NodeValue> values;  // the decoder's coefficients then
  std::vector<Vec3d> base;        // the decoder's base positions then
};

struct ZerotreeEncoderInput {
  ZerotreeLayout layout;
  const EncoderTree* tree = nullptr;
  std::vector<std::uint32_t> base_q;  // 3 per base vertex, in [0, 2^bits)
  // For closed-loop checkpoints (dequantization).
  bool checkpoints = false;
  double step = 0;
  bool weighting = true;
  bool tangent_weighting = true;
  Vec3d bbox_min;
};

struct ZerotreeEncoded {
  std::vector<std::uint8_t> payload;
  double part_bytes[4] = {0, 0, 0, 0};
  std::uint64_t total_nodes = 0;
  // (bytes needed, nodes materialized so far): the node budget of a cut.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> budget_events;
  std::vector<ZerotreeCheckpoint> checkpoints;
};

ZerotreeEncoded encode_zerotree(const ZerotreeEncoderInput& input);

}  // namespace nmc::detail
