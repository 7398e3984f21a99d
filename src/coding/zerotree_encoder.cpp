// Zerotree encoder (see zerotree_encoder.h and zerotree_shared.h).
//
// This work is based on: Said, Pearlman, SPIHT (1996); Khodakovsky,
// Schröder, Sweldens, "Progressive Geometry Compression" (2000).
#include "coding/zerotree_encoder.h"

#include <cstdlib>

#include "coding/arith_encoder.h"
#include "coding/zerotree_decoder.h"

namespace nmc::detail {

void EncoderTree::compute_maxima(const std::vector<std::uint32_t>& order) {
  for (int c = 0; c < kComponents; ++c) {
    max_d[c].assign(children.size(), 0);
    max_l[c].assign(children.size(), 0);
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const std::uint32_t t = *it;
      std::uint32_t d = 0, l = 0;
      for (std::uint32_t ch : children[t]) {
        if (ch == kNoNode) continue;
        const auto mag = static_cast<std::uint32_t>(std::abs(q[c][ch]));
        d = std::max({d, mag, max_d[c][ch]});
        l = std::max(l, max_d[c][ch]);
      }
      max_d[c][t] = d;
      max_l[c][t] = l;
    }
  }
}

namespace {

class EncoderIo {
 public:
  EncoderIo(const ZerotreeEncoderInput& in, ZerotreeState& state, ZerotreeEncoded& out)
      : in_(in), tree_(*in.tree), state_(state), out_(out) {
    for (int c = 0; c < kComponents; ++c) enc_[c] = tree_.root_node;
  }

  int code(BitModel& model, int bit) {
    cost_[part_] += bit_cost_fixed(model, bit);
    coder_.encode(model, bit);
    return bit;
  }
  // Checkpoints: a decoder given `target` bytes stops at the first symbol
  // needing more; its state is ours before this symbol's unit is applied.
  bool stop() {
    while (next_target_ < targets_.size() && coder_.bytes_needed() > targets_[next_target_].first) {
      snapshot(targets_[next_target_].first, targets_[next_target_].second);
      ++next_target_;
    }
    return false;
  }
  bool budget(std::uint64_t total) {
    out_.budget_events.emplace_back(coder_.bytes_needed(), total);
    return true;
  }
  void set_part(int part) { part_ = part; }
  void end_of_plane(int n) {
    ++planes_;
    if (in_.checkpoints) targets_.emplace_back(coder_.bytes_needed(), n);
  }
  int point_sig(int c, std::uint32_t id, int n) const {
    const std::uint32_t t = enc_[c][id];
    return t != kNoNode && static_cast<std::uint32_t>(std::abs(tree_.q[c][t])) >= (1u << n);
  }
  int desc_sig(int c, std::uint32_t id, int n) const {
    const std::uint32_t t = enc_[c][id];
    return t != kNoNode && tree_.max_d[c][t] >= (1u << n);
  }
  int grand_sig(int c, std::uint32_t id, int n) const {
    const std::uint32_t t = enc_[c][id];
    return t != kNoNode && tree_.max_l[c][t] >= (1u << n);
  }
  int sign(int c, std::uint32_t id) const {
    const std::uint32_t t = enc_[c][id];
    return t != kNoNode && tree_.q[c][t] < 0;
  }
  int mag_bit(int c, std::uint32_t id, int n) const {
    const std::uint32_t t = enc_[c][id];
    return t != kNoNode && ((static_cast<std::uint32_t>(std::abs(tree_.q[c][t])) >> n) & 1u);
  }
  int base_bit(std::size_t i, int n) const { return static_cast<int>((in_.base_q[i] >> n) & 1u); }
  void on_children(int c, std::uint32_t parent) {
    const std::uint32_t t = enc_[c][parent];
    const ZtNode& p = state_.comp[c].nodes[parent];
    for (std::uint32_t k = 0; k < p.num_children; ++k) enc_[c].push_back(t == kNoNode ? kNoNode : tree_.children[t][k]);
  }

  void finish() {
    // Targets beyond the last symbol: the whole stream.
    while (next_target_ < targets_.size()) {
      snapshot(targets_[next_target_].first, targets_[next_target_].second);
      ++next_target_;
    }
    out_.payload = coder_.finish();
    for (int p = 0; p < 4; ++p) out_.part_bytes[p] = static_cast<double>(cost_[p]) / 65536.0 / 8.0;
  }

 private:
  void snapshot(std::uint64_t bytes, int plane) {
    ZerotreeCheckpoint cp;
    cp.bytes = bytes;
    cp.plane = plane;
    cp.planes_completed = planes_;
    cp.values = collect_values(state_, in_.step, in_.weighting, in_.tangent_weighting);
    cp.base = collect_base(state_, in_.bbox_min, in_.step);
    out_.checkpoints.push_back(std::move(cp));
  }

  const ZerotreeEncoderInput& in_;
  const EncoderTree& tree_;
  ZerotreeState& state_;
  ZerotreeEncoded& out_;
  ArithEncoder coder_;
  int planes_ = 0;                                           // end_of_plane() calls so far
  std::array<std::vector<std::uint32_t>, kComponents> enc_;  // materialized node -> tree node
  std::vector<std::pair<std::uint64_t, int>> targets_;
  std::size_t next_target_ = 0;
  int part_ = 0;
  std::uint64_t cost_[4] = {0, 0, 0, 0};
};

}  // namespace

ZerotreeEncoded encode_zerotree(const ZerotreeEncoderInput& in) {
  ZerotreeEncoded out;
  ZerotreeState state;
  state.init(in.layout);
  EncoderIo io(in, state, out);
  run_zerotree(state, io);
  io.finish();
  out.total_nodes = state.total_nodes;
  return out;
}

}  // namespace nmc::detail
