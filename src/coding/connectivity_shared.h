// Base-mesh connectivity coding: the state both sides maintain.
//
// This work is based on: Rossignac, "Edgebreaker: Connectivity Compression
// for Triangle Meshes" (1999) — a face-by-face traversal whose gates are
// boundary edges of the decoded region, with C/L/R/S-like symbols; the
// region-growing view of Touma, Gotsman, "Triangle Mesh Compression" (1998).
//
// Scheme (normative description: docs/FORMAT.md §2.4). Each boundary loop of
// the base is first closed by a dummy vertex fanned to the loop, so the coder
// only sees closed oriented manifolds. Per connected component: a seed face
// of three new vertices, then gates are popped from a stack; for gate a->b
// (a half-edge of the decoded region whose face across is not decoded yet)
// the face across is (b, a, c), coded as
//   C  c is a new vertex (then one bit: c is a dummy);
//   L  c is the start of the boundary half-edge before the gate;
//   R  c is the end of the boundary half-edge after the gate;
//   S  c is any decoded vertex: its id in ceil(log2(decoded vertices)) bits,
//      then, if the new face shares no edge with the decoded region besides
//      the gate, which boundary gap of c it fills (index among c's outgoing
//      boundary half-edges, ceil(log2 count) bits).
// The new half-edges a->c and c->b replace the gate in its loop; a new
// half-edge whose twin is on the region boundary is zipped with it. The new
// gates a->c, then c->b, are pushed (c->b is popped first).
//
// ActiveBoundary holds the region boundary as linked half-edges; encoder and
// decoder drive it identically, so every decision depends on coded symbols
// only.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "nmc/status.h"

namespace nmc::detail {

enum ConnectivitySymbol : int { kSymC = 0, kSymL = 1, kSymR = 2, kSymS = 3 };

// Limits checked by the decoder (and the encoder, which refuses bigger bases).
inline constexpr std::uint32_t kMaxBaseVertices = 1u << 20;
inline constexpr std::uint32_t kMaxBaseFaces = 1u << 21;

class ActiveBoundary {
 public:
  struct HalfEdge {
    std::uint32_t from, to, next, prev;
    bool alive;
  };

  explicit ActiveBoundary(std::size_t vertex_hint);

  // Three new half-edges a->b, b->c, c->a forming a loop; returns the id of a->b.
  std::uint32_t add_seed(std::uint32_t a, std::uint32_t b, std::uint32_t c);
  // Replaces gate g by a->c, c->b (c = `c`), zips twins; returns false when
  // the new face needs a gap choice (no twin found and c was already on the
  // boundary): call glue() then.
  struct Attach {
    std::uint32_t h1, h2;  // ids of a->c and c->b
    bool needs_glue;
  };
  Attach attach(std::uint32_t g, std::uint32_t c, bool c_is_new);
  // Candidate gaps of c for glue(): c's outgoing live boundary half-edges
  // other than `exclude`, in id order.
  void gaps(std::uint32_t c, std::uint32_t exclude, std::vector<std::uint32_t>& out) const;
  // Links h1 (a->c) to the gap `o` (an outgoing half-edge of c) and the
  // half-edge before o to h2 (c->b).
  void glue(const Attach& attach, std::uint32_t o);

  const HalfEdge& at(std::uint32_t h) const { return edges_[h]; }
  bool alive(std::uint32_t h) const { return edges_[h].alive; }
  std::uint32_t find(std::uint32_t from, std::uint32_t to) const;
  std::size_t size() const { return edges_.size(); }

 private:
  std::uint32_t create(std::uint32_t from, std::uint32_t to);
  void kill(std::uint32_t h);
  void link(std::uint32_t a, std::uint32_t b) {
    edges_[a].next = b;
    edges_[b].prev = a;
  }
  void zip(std::uint32_t x, std::uint32_t y);

  std::vector<HalfEdge> edges_;
  std::unordered_map<std::uint64_t, std::uint32_t> live_;  // (from, to) -> id, live only
  std::vector<std::vector<std::uint32_t>> out_of_;         // live outgoing half-edges per vertex
};

// Bits needed to code a value in [0, n): ceil(log2 n), 0 for n <= 1.
inline int bits_for(std::uint64_t n) {
  int b = 0;
  while (b < 63 && (std::uint64_t{1} << b) < n) ++b;
  return b;
}

// Context of the symbol models: the previous symbol.
inline constexpr int kConnectivityContexts = 4;

}  // namespace nmc::detail
