// Edge trees over a SemiRegularMesh, defined independently of face
// numbering, so that an encoder (its full hierarchy) and a decoder (the
// hierarchy it grows from decoded significance) name the same tree nodes.
//
// This work is based on: Khodakovsky, Schröder, Sweldens, "Progressive
// Geometry Compression" (2000) — zerotrees on edges; Khodakovsky, Guskov,
// "Compression of Normal Meshes" (2003) — virtual zeros of adaptive trees.
//
// A tree node is a *directed* edge of some level: a TreeEdge is an EdgeRef
// plus a flag that reverses it (so a node keeps its direction whichever of
// its two faces happens to be split). For the directed edge a->b of level j
// with left face L and right face R, the children at level j+1 are
//   slot 0: a->m (the half at a)        slot 2: m_ca->m_cb, parallel to ab in L
//   slot 1: m->b (the half at b)        slot 3: m_da->m_db, parallel to ab in R
// (m the odd vertex of ab). Roots are the base edges in the order of
// SemiRegularMesh::edges(0), directed as their canonical refs, so a boundary
// root has its face on the left and has no slot 3. Slots 0 and 1 of a
// boundary node are boundary nodes; slots 2 and 3 are interior.
//
// Potential tree. Node ids are (level, index): roots have index < E0, and
// the children of (j, i) are (j+1, 4i + slot). Every potential node of level
// < J exists structurally, whether or not the encoder's hierarchy split a
// face there (its coefficient is then a virtual zero).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mesh/semi_regular_mesh.h"

namespace nmc::detail {

struct TreeEdge {
  EdgeRef ref;
  bool reversed = false;
  bool valid() const { return ref.valid(); }
};

// The face on the left (side 0) or right (side 1) of the directed edge, with
// the local index of the edge in it, or an invalid ref.
// (Inline, with tree_child: called per node and per split by the decoder's grower.)
inline EdgeRef tree_side(const SemiRegularMesh& mesh, int level, TreeEdge e, int side) {
  // The ref itself has its face on the left of its own direction.
  const bool own = (side == 0) != e.reversed;
  return own ? e.ref : mesh.opposite(level, e.ref);
}

// The child in `slot` (0..3) of node e of `level`, or an invalid TreeEdge if
// the face it lies in is not split (slots 0/1 need either face split, slot 2
// the left face, slot 3 the right face).
inline TreeEdge tree_child(const SemiRegularMesh& mesh, int level, TreeEdge e, int slot) {
  const auto u = [](int k) { return static_cast<std::uint32_t>(k); };
  const auto next3 = [](int k) { return k == 2 ? 0 : k + 1; };
  const auto prev3 = [](int k) { return k == 0 ? 2 : k - 1; };
  const EdgeRef left = tree_side(mesh, level, e, 0), right = tree_side(mesh, level, e, 1);
  const std::uint32_t cl = left.valid() ? mesh.first_child(level, left.face) : kNoIndex;
  const std::uint32_t cr = right.valid() ? mesh.first_child(level, right.face) : kNoIndex;
  // In L, edge kl runs a->b; in R, edge kr runs b->a.
  const int kl = left.k, kr = right.k;
  switch (slot) {
    case 0:
      if (cl != kNoIndex) return {{cl + u(kl), 0}, false};
      if (cr != kNoIndex) return {{cr + u(next3(kr)), 2}, true};
      return {};
    case 1:
      if (cl != kNoIndex) return {{cl + u(next3(kl)), 2}, false};
      if (cr != kNoIndex) return {{cr + u(kr), 0}, true};
      return {};
    case 2:
      if (cl != kNoIndex) return {{cl + u(prev3(kl)), 1}, false};
      return {};
    default:
      if (cr != kNoIndex) return {{cr + 3, static_cast<std::uint8_t>(next3(kr))}, false};
      return {};
  }
}

// The odd vertex on e, or kNoIndex.
inline std::uint32_t tree_vertex(const SemiRegularMesh& mesh, int level, TreeEdge e) {
  return mesh.midpoint(level, e.ref.face, e.ref.k);
}

// The tail (start vertex) of the directed edge.
inline std::uint32_t tree_tail(const SemiRegularMesh& mesh, int level, TreeEdge e) {
  const Triangle& t = mesh.corners(level, e.ref.face);
  return e.reversed ? t[(e.ref.k + 1) % 3] : t[e.ref.k];
}

// Tangential components are coded relative to the tree direction: the
// wavelet's frame takes t1 along the vertex's parent edge as the hierarchy
// happened to store it, which differs between encoder and decoder. Returns
// -1 when that stored direction opposes the tree direction (whose tail is
// `tail`), so that (t1, t2) must be negated.
inline double frame_sign(const SemiRegularMesh& mesh, std::uint32_t vertex, std::uint32_t tail) {
  const EdgeRef e = mesh.parent_edge(vertex);
  return mesh.corners(mesh.birth_level(vertex) - 1, e.face)[e.k] == tail ? 1.0 : -1.0;
}

// The roots: the base edges, directed as their canonical refs.
std::vector<TreeEdge> tree_roots(const SemiRegularMesh& mesh);

// A node key that sorts parents before children: level in the top 8 bits.
inline std::uint64_t node_key(int level, std::uint64_t index) {
  return (static_cast<std::uint64_t>(level) << 56) | index;
}
inline int key_level(std::uint64_t key) { return static_cast<int>(key >> 56); }
inline std::uint64_t key_index(std::uint64_t key) { return key & ((std::uint64_t{1} << 56) - 1); }

}  // namespace nmc::detail
