// Zerotree decoder (see zerotree_decoder.h and zerotree_shared.h).
//
// This work is based on: Said, Pearlman, SPIHT (1996); Khodakovsky,
// Schröder, Sweldens, "Progressive Geometry Compression" (2000).
#include "coding/zerotree_decoder.h"

#include <algorithm>
#include <array>

#include "coding/arith_decoder.h"

namespace nmc::detail {
namespace {

class DecoderIo {
 public:
  DecoderIo(std::span<const std::uint8_t> payload, bool complete, std::uint64_t budget, bool tally)
      : coder_(payload, complete), budget_(budget), tally_(tally) {}

  int code(BitModel& model, int) {
    if (!tally_) return coder_.decode(model);
    const BitModel before = model;
    const int bit = coder_.decode(model);
    cost_[part_] += bit_cost_fixed(before, bit);
    return bit;
  }
  bool stop() const { return coder_.exhausted(); }
  bool budget(std::uint64_t total) const { return total <= budget_; }
  void set_part(int part) { part_ = part; }
  void end_of_plane(int) { ++planes_; }
  static int point_sig(int, std::uint32_t, int) { return 0; }
  static int desc_sig(int, std::uint32_t, int) { return 0; }
  static int grand_sig(int, std::uint32_t, int) { return 0; }
  static int sign(int, std::uint32_t) { return 0; }
  static int mag_bit(int, std::uint32_t, int) { return 0; }
  static int base_bit(std::size_t, int) { return 0; }
  static void on_children(int, std::uint32_t) {}

  const ArithDecoder& coder() const { return coder_; }
  int planes() const { return planes_; }
  double cost_bytes(int part) const { return static_cast<double>(cost_[part]) / 65536.0 / 8.0; }

 private:
  ArithDecoder coder_;
  std::uint64_t budget_;
  bool tally_;
  int part_ = 0;
  int planes_ = 0;
  std::uint64_t cost_[4] = {0, 0, 0, 0};
};

}  // namespace

ZerotreeDecoded decode_zerotree(const ZerotreeLayout& layout, std::span<const std::uint8_t> payload, bool complete,
                                std::uint64_t node_budget, bool tally) {
  ZerotreeDecoded out;
  out.state.init(layout);
  DecoderIo io(payload, complete, node_budget, tally);
  out.result = run_zerotree(out.state, io);
  // Only the nodes and the LSP are read afterwards (collect_values): free the
  // pass lists and the growth slack of the others (up to half of them) now,
  // one vector at a time, before the decoder builds its output beside them.
  for (ComponentState& c : out.state.comp) {
    PodVector<std::uint32_t>().swap(c.lip);
    PodVector<LisEntry>().swap(c.lis);
    c.nodes.shrink_to_fit();
    c.lsp.shrink_to_fit();
  }
  out.bytes_used = io.coder().bytes_used();
  out.planes_completed = io.planes();
  for (int p = 0; p < 4; ++p) out.part_bytes[p] = io.cost_bytes(p);
  return out;
}

std::vector<NodeValue> collect_values(const ZerotreeState& state, double step, bool weighting, bool tangent_weighting) {
  // The three components' materialized trees are walked in lockstep, level
  // by level. Within a level, key order is index order, i.e. the order of
  // the parents followed by the slot, and children are stored by slot
  // (trap 5): so emitting each level's nodes in parent order, slot by slot,
  // yields the node list in key order without a sort. A cursor holds a
  // node's materialized id in each component (or kNoNode); the cursors of a
  // level map one to one, in order, onto that level's segment of the output
  // (a node is appended when its parent is visited).
  using Cursor = std::array<std::uint32_t, kComponents>;
  std::size_t largest = 0;
  for (int c = 0; c < kComponents; ++c) largest = std::max(largest, state.comp[c].nodes.size());
  std::vector<NodeValue> values;
  // The union has at least the largest component's nodes, and the three
  // trees mostly overlap: the margin usually avoids a reallocation (a peak).
  values.reserve(largest + largest / 4);
  std::vector<Cursor> level_nodes, next;
  const std::size_t roots = state.layout.root_boundary.size();
  level_nodes.reserve(roots);
  for (std::size_t r = 0; r < roots; ++r) {
    const auto id = static_cast<std::uint32_t>(r);  // roots are nodes 0..E0-1 of every component
    level_nodes.push_back({id, id, id});
    NodeValue root;
    root.link = id;
    values.push_back(root);
  }
  for (std::size_t level_begin = 0; !level_nodes.empty();) {
    next.clear();
    const std::size_t level_end = values.size();
    for (std::size_t i = 0; i < level_nodes.size(); ++i) {
      const Cursor& cur = level_nodes[i];
      const auto position = static_cast<std::uint32_t>(level_begin + i);
      NodeValue& out = values[position];
      const std::uint8_t level = out.level;
      int children = 0;
      for (int c = 0; c < kComponents; ++c) {
        const std::uint32_t id = cur[static_cast<std::size_t>(c)];
        if (id == kNoNode) continue;
        const ZtNode& n = state.comp[c].nodes[id];
        if (n.first_child != kNoNode) children = std::max(children, static_cast<int>(n.num_children));
        if (n.lsp == kNoNode) continue;
        const LspEntry& e = state.comp[c].lsp[n.lsp];
        const double magnitude =
            estimate(e.mag, e.plane) * step / detail_weight(e.level, c, weighting, tangent_weighting);
        out.value[c] = e.negative ? -magnitude : magnitude;
        out.coded = true;
      }
      for (int slot = 0; slot < children; ++slot) {
        Cursor child{kNoNode, kNoNode, kNoNode};
        for (int c = 0; c < kComponents; ++c) {
          if (cur[static_cast<std::size_t>(c)] == kNoNode) continue;
          const ZtNode& n = state.comp[c].nodes[cur[static_cast<std::size_t>(c)]];
          if (n.first_child != kNoNode && slot < n.num_children)
            child[static_cast<std::size_t>(c)] = n.first_child + static_cast<std::uint32_t>(slot);
        }
        next.push_back(child);
        NodeValue node;
        node.link = position;
        node.level = static_cast<std::uint8_t>(level + 1);
        node.slot = static_cast<std::uint8_t>(slot);
        values.push_back(node);  // `out` may dangle from here on
      }
    }
    level_begin = level_end;
    level_nodes.swap(next);
  }
  return values;
}

std::vector<Vec3d> collect_base(const ZerotreeState& state, Vec3d bbox_min, double step) {
  std::vector<Vec3d> base(state.layout.base_vertices);
  for (std::size_t v = 0; v < base.size(); ++v)
    for (int c = 0; c < 3; ++c) {
      const std::size_t i = 3 * v + static_cast<std::size_t>(c);
      base[v][c] = bbox_min[c] + estimate(state.base_value[i], state.base_plane[i]) * step;
    }
  return base;
}

}  // namespace nmc::detail
