// SPIHT on 4-ary edge trees, shared by the zerotree encoder and decoder: the
// node layout, the contexts and the whole pass schedule. The schedule is one
// template, instantiated by both sides with an Io policy that either codes a
// known bit (encoder) or decodes it (decoder), so their control flow cannot
// drift apart.
//
// This work is based on: Said, Pearlman, "A New, Fast, and Efficient Image
// Codec Based on Set Partitioning in Hierarchical Trees" (1996); Khodakovsky,
// Schröder, Sweldens, "Progressive Geometry Compression" (2000) — zerotrees
// on edges, three interleaved component coders, progressive scale
// coefficients; Khodakovsky, Guskov, "Compression of Normal Meshes" (2003).
//
// READ ME FIRST — traps:
// 1. The tree is the *potential* tree of edge_tree.h down to the encoder's
//    depth J: a node of edge level j has children iff j + 1 <= J - 1, whether
//    or not the encoder split a face there. Emptiness tests (D(e), L(e)) use
//    that structure only; the encoder's virtual zeros simply never become
//    significant. Using the encoder's actual tree would make the decoder's
//    control flow depend on data it does not have.
// 2. Context choices read only state both sides share (significance of
//    parent and siblings, levels), never coefficient values.
// 3. An estimate changes only after the last symbol of its unit is known to
//    be backed by bytes (sig + sign, a refinement bit, a base bit): the
//    policy's stop() is checked after every symbol and the pass returns at
//    once. The encoder's stop() is where it takes closed-loop snapshots.
// 4. Refinement at plane n covers the LSP entries that were significant
//    before this plane's sorting pass (lsp_before), per component.
// 5. Children are appended consecutively (first_child .. + count), so
//    sibling contexts are O(1); never reorder the node array.
//
// Round order at plane n (from the base's top plane down to 0):
//   base bit n of every base coordinate (vertex order, x y z), if n < bits;
//   if n <= top: sorting N, sorting T1, sorting T2, refinement N, T1, T2.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "coding/arith_shared.h"
#include "coding/edge_tree.h"
#include "core/pod_vector.h"

namespace nmc::detail {

inline constexpr int kComponents = 3;
inline constexpr int kLevelContexts = 8;
inline constexpr std::uint32_t kNoNode = 0xffffffffu;

// 16 bytes: the LIP and LIS passes touch every node of a plane, so the node
// array is kept small. A node's index in the potential tree is not stored:
// collect_values() recomputes it while walking from the roots.
struct ZtNode {
  std::uint32_t parent = kNoNode;       // materialized parent (same component)
  std::uint32_t first_child = kNoNode;  // children are consecutive
  std::uint32_t lsp = kNoNode;          // its LSP entry once significant
  std::uint8_t level = 0;
  std::uint8_t boundary : 1 = 0;
  std::uint8_t significant : 1 = 0;
  std::uint8_t num_children = 0;
  // Significant children so far: the LIP context of a child counts its
  // significant siblings, and a child being coded is itself insignificant,
  // so this is that count without visiting the siblings.
  std::uint8_t sig_children = 0;
};
static_assert(sizeof(ZtNode) == 16);

// A significant node's magnitude state lives in its LSP entry rather than in
// the node, so that the refinement pass (every significant node at every
// plane) streams through one array instead of gathering from the nodes.
struct LspEntry {
  std::uint32_t node = 0;
  std::uint32_t mag = 0;   // known magnitude bits (integer units)
  std::int8_t plane = 0;   // lowest known plane
  std::uint8_t level = 0;  // copy of the node's level (refinement context)
  std::uint8_t negative = 0;
};

struct ComponentContexts {
  BitModel lip[kLevelContexts][2][3];
  BitModel set_a[kLevelContexts][2];
  BitModel set_b[kLevelContexts];
  BitModel sign[kLevelContexts];
  BitModel refine[2][kLevelContexts];
};

struct LisEntry {
  std::uint32_t node;
  std::uint8_t type_b;
};

// The arrays grow one element at a time to sizes known only at the end:
// PodVector grows them without a copy where realloc can (core/pod_vector.h).
struct ComponentState {
  PodVector<ZtNode> nodes;
  PodVector<std::uint32_t> lip;
  PodVector<LspEntry> lsp;
  PodVector<LisEntry> lis;
  std::size_t lsp_before = 0;
  ComponentContexts ctx;
};

struct ZerotreeLayout {
  int depth = 0;       // J: odd vertices exist at levels 1..J, edge levels 0..J-1
  int base_bits = 0;   // bits per base coordinate
  int top_plane = -1;  // highest zerotree plane (-1: all details zero)
  std::uint32_t base_vertices = 0;
  std::vector<std::uint8_t> root_boundary;  // per root (base edge)
};

enum class RunResult { Complete, Stopped, OverBudget };

struct ZerotreeState {
  ZerotreeLayout layout;
  std::array<ComponentState, kComponents> comp;
  std::vector<std::uint32_t> base_value;  // 3 per base vertex: known bits
  std::vector<std::int8_t> base_plane;    // lowest known plane, base_bits when none
  // Base bit contexts by plane and by the previous vertex (decoding order,
  // which follows the connectivity traversal, so it is usually a neighbour):
  // 0 its known higher bits of this coordinate differ, 1/2 they agree and
  // its bit at this plane is 0/1.
  BitModel base_models[32][3];
  std::uint64_t total_nodes = 0;

  void init(ZerotreeLayout l) {
    layout = std::move(l);
    base_value.assign(std::size_t{layout.base_vertices} * 3, 0);
    base_plane.assign(std::size_t{layout.base_vertices} * 3, static_cast<std::int8_t>(layout.base_bits));
    total_nodes = 0;
    for (ComponentState& c : comp) {
      c = ComponentState{};
      const std::size_t roots = layout.root_boundary.size();
      c.nodes.resize(roots);
      c.lip.resize(roots);
      for (std::size_t r = 0; r < roots; ++r) {
        ZtNode& n = c.nodes[r];
        n.boundary = layout.root_boundary[r] & 1u;
        c.lip[r] = static_cast<std::uint32_t>(r);
        if (has_children(0)) c.lis.push_back({static_cast<std::uint32_t>(r), 0});
      }
      total_nodes += roots;
    }
  }
  bool has_children(int level) const { return level + 1 <= layout.depth - 1; }
  bool has_grandchildren(int level) const { return level + 2 <= layout.depth - 1; }
};

inline int level_ctx(int level) { return std::min(level, kLevelContexts - 1); }

// The plane of the first round: the base coordinates' top bit or the
// zerotree's top plane, whichever is higher. Round k (k = 1, 2, ...)
// completes plane first_plane - k + 1.
inline int first_plane(int base_bits, int top_plane) { return std::max(base_bits - 1, top_plane); }

// Runs the whole schedule. Io must provide:
//   int code(BitModel&, int bit)  — encoder: codes `bit`, returns it; decoder: returns the decoded bit
//   int code_bypass(int bit)
//   bool stop()                   — true: the last symbol is not backed by bytes; abandon
//   bool budget(std::uint64_t total_nodes) — false: over the node budget
//   int point_sig(int c, std::uint32_t node, int n), desc_sig(...), grand_sig(...)
//   int sign(int c, std::uint32_t node), mag_bit(int c, std::uint32_t node, int n)
//   int base_bit(std::size_t i, int n)
//   void on_children(int c, std::uint32_t parent)   — after children are appended
//   void set_part(int part)       — 0 base positions, 1 + c component c (statistics)
//   void end_of_plane(int n)      — after the round of plane n
template <class Io>
RunResult run_zerotree(ZerotreeState& s, Io& io) {
  const int top = s.layout.top_plane;
  const int start = first_plane(s.layout.base_bits, top);
  auto lip_ctx = [&](ComponentState& c, const ZtNode& node) -> BitModel& {
    int parent_sig = 0, siblings = 0;
    if (node.parent != kNoNode) {
      const ZtNode& p = c.nodes[node.parent];
      parent_sig = p.significant;
      siblings = p.sig_children;
    }
    return c.ctx.lip[level_ctx(node.level)][parent_sig][std::min(siblings, 2)];
  };
  // Significance of a point at plane n (with sign); returns false to abandon.
  auto code_point = [&](int ci, std::uint32_t id, int n, bool& significant) -> bool {
    ComponentState& c = s.comp[ci];
    const int bit = io.code(lip_ctx(c, c.nodes[id]), io.point_sig(ci, id, n));
    if (io.stop()) return false;
    significant = bit != 0;
    if (!bit) return true;
    const int negative = io.code(c.ctx.sign[level_ctx(c.nodes[id].level)], io.sign(ci, id));
    if (io.stop()) return false;
    ZtNode& node = c.nodes[id];
    node.significant = 1;
    if (node.parent != kNoNode) ++c.nodes[node.parent].sig_children;
    node.lsp = static_cast<std::uint32_t>(c.lsp.size());
    c.lsp.push_back({id, 1u << n, static_cast<std::int8_t>(n), node.level, static_cast<std::uint8_t>(negative)});
    return true;
  };
  auto sorting = [&](int ci, int n) -> RunResult {
    ComponentState& c = s.comp[ci];
    c.lsp_before = c.lsp.size();
    // 1. LIP.
    std::size_t keep = 0;
    for (std::size_t i = 0; i < c.lip.size(); ++i) {
      const std::uint32_t id = c.lip[i];
      bool sig = false;
      if (!code_point(ci, id, n, sig)) return RunResult::Stopped;
      if (!sig) c.lip[keep++] = id;
    }
    c.lip.resize(keep);
    // 2. LIS, including entries appended during the pass.
    for (std::size_t i = 0; i < c.lis.size(); ++i) {
      const LisEntry entry = c.lis[i];
      if (entry.node == kNoNode) continue;
      const std::uint32_t id = entry.node;
      const int level = c.nodes[id].level;
      if (!entry.type_b) {
        const int bit = io.code(c.ctx.set_a[level_ctx(level)][c.nodes[id].significant], io.desc_sig(ci, id, n));
        if (io.stop()) return RunResult::Stopped;
        if (!bit) continue;
        // Materialize the children (the potential tree: 3 at the boundary).
        const int count = c.nodes[id].boundary ? 3 : 4;
        s.total_nodes += static_cast<std::uint64_t>(count);
        if (!io.budget(s.total_nodes)) return RunResult::OverBudget;
        const auto first = static_cast<std::uint32_t>(c.nodes.size());
        for (int slot = 0; slot < count; ++slot) {
          ZtNode child;
          child.parent = id;
          child.level = static_cast<std::uint8_t>(level + 1);
          child.boundary = slot <= 1 ? c.nodes[id].boundary : 0u;
          c.nodes.push_back(child);
        }
        c.nodes[id].first_child = first;
        c.nodes[id].num_children = static_cast<std::uint8_t>(count);
        io.on_children(ci, id);
        for (int slot = 0; slot < count; ++slot) {
          const std::uint32_t child = first + static_cast<std::uint32_t>(slot);
          bool sig = false;
          if (!code_point(ci, child, n, sig)) return RunResult::Stopped;
          if (!sig) c.lip.push_back(child);
        }
        if (s.has_grandchildren(level)) c.lis.push_back({id, 1});
        c.lis[i].node = kNoNode;
      } else {
        const int bit = io.code(c.ctx.set_b[level_ctx(level)], io.grand_sig(ci, id, n));
        if (io.stop()) return RunResult::Stopped;
        if (!bit) continue;
        const ZtNode& node = c.nodes[id];
        for (std::uint32_t k = 0; k < node.num_children; ++k) c.lis.push_back({node.first_child + k, 0});
        c.lis[i].node = kNoNode;
      }
    }
    std::size_t out = 0;
    for (const LisEntry& e : c.lis)
      if (e.node != kNoNode) c.lis[out++] = e;
    c.lis.resize(out);
    return RunResult::Complete;
  };
  auto refinement = [&](int ci, int n) -> RunResult {
    ComponentState& c = s.comp[ci];
    for (std::size_t i = 0; i < c.lsp_before; ++i) {
      LspEntry& e = c.lsp[i];
      const int first = e.plane == n + 1 && (e.mag >> (n + 1)) == 1u;
      const int bit = io.code(c.ctx.refine[first][level_ctx(e.level)], io.mag_bit(ci, e.node, n));
      if (io.stop()) return RunResult::Stopped;
      e.mag |= static_cast<std::uint32_t>(bit) << n;
      e.plane = static_cast<std::int8_t>(n);
    }
    return RunResult::Complete;
  };
  for (int n = start; n >= 0; --n) {
    if (n < s.layout.base_bits) {
      io.set_part(0);
      for (std::size_t i = 0; i < s.base_value.size(); ++i) {
        int context = 0;
        if (i >= 3) {
          const std::uint32_t prev = s.base_value[i - 3];
          if ((prev >> (n + 1)) == (s.base_value[i] >> (n + 1))) context = 1 + static_cast<int>((prev >> n) & 1u);
        }
        const int bit = io.code(s.base_models[n][context], io.base_bit(i, n));
        if (io.stop()) return RunResult::Stopped;
        s.base_value[i] |= static_cast<std::uint32_t>(bit) << n;
        s.base_plane[i] = static_cast<std::int8_t>(n);
      }
    }
    if (n <= top) {
      for (int ci = 0; ci < kComponents; ++ci) {
        io.set_part(1 + ci);
        const RunResult r = sorting(ci, n);
        if (r != RunResult::Complete) return r;
      }
      for (int ci = 0; ci < kComponents; ++ci) {
        io.set_part(1 + ci);
        const RunResult r = refinement(ci, n);
        if (r != RunResult::Complete) return r;
      }
    }
    io.end_of_plane(n);
  }
  return RunResult::Complete;
}

// The estimate of a magnitude whose bits >= plane are known: the middle of
// the remaining interval.
inline double estimate(std::uint32_t mag, int plane) {
  return plane > 0 ? static_cast<double>(mag) + static_cast<double>(1u << (plane - 1)) : static_cast<double>(mag);
}

// Level weight: details of edge level j are multiplied by 2^-j before
// quantization when weighting is on.
inline double level_weight(int level, bool weighting) {
  return weighting ? 1.0 / static_cast<double>(1u << level) : 1.0;
}

// Component weight: the tangential components (1, 2) of a detail are
// multiplied by 1/2 before quantization when tangent weighting is on. A
// detail's tangential error moves its vertex along the surface, which
// changes the surface less than the same normal error, so its bits can
// arrive a plane later (FORMAT.md 2.5).
inline double component_weight(int component, bool tangent_weighting) {
  return component != 0 && tangent_weighting ? 0.5 : 1.0;
}

// The weight of component c of an edge-level-j detail: q = round(d · w / step)
// in the encoder, d = ±e · step / w in the decoder (one definition, so the
// closed loop reproduces the decoder bit for bit).
inline double detail_weight(int level, int component, bool weighting, bool tangent_weighting) {
  return level_weight(level, weighting) * component_weight(component, tangent_weighting);
}

}  // namespace nmc::detail
