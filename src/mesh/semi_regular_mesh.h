// SemiRegularMesh: a base mesh M0 refined by 1-to-4 splits, adaptively.
//
// This work is based on: Lounsbery, DeRose, Warren, "Multiresolution analysis
// for surfaces of arbitrary topological type" (1997) for the hierarchy, and
// Khodakovsky, Schröder, Sweldens, "Progressive Geometry Compression" (2000)
// for the edge trees.
//
// Terms (../shared/DESIGN.md §1). Level 0 holds the base faces. Splitting a
// face f = (v0, v1, v2) of level j creates its four children at level j+1,
//   c0 = (v0, m0, m2),  c1 = (v1, m1, m0),  c2 = (v2, m2, m1),  c3 = (m0, m1, m2),
// stored contiguously (child k is "the corner child at v_k", c3 the centre),
// where m_k is the odd vertex born on edge k = (v_k, v_{k+1}) of f. Edge k of
// a face always runs from corner k to corner k+1 (counter-clockwise).
//
// Adaptivity and the restriction invariant. A face may stay unsplit at any
// level. Refinement is *restricted*: when a face of level j is split, every
// level-j face around each of its three vertices exists (it is created, by
// splitting coarser faces with zero details, if need be). So every odd vertex
// born on a level-j edge has its full Butterfly and Loop stencils at level j,
// and a leaf face's edges carry at most one odd vertex each (the neighbours
// differ by at most one level), which is what crack-free extraction uses.
//
// Vertex numbering. Base vertices keep their indices. split() creates odd
// vertices in call order; canonicalize() renumbers vertices level by level
// and faces in parent order, so that the vertices born at level <= j are
// exactly [0, num_vertices_up_to(j)). Encoder and decoder derive the same
// numbering from the split flags alone.
//
// Memory: per face 12 B (corners) + 12 B (twin edges) + 1 B (boundary bits)
// + 4 B (first child, non-finest levels) + 1 B (parent, amortized over four
// children); per vertex 1 B (level) + 4 B (parent edge) + 1 B (flags) + the
// caller's positions. About 100 B per finest-level vertex in all.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/pod_vector.h"
#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc {

inline constexpr std::uint32_t kNoIndex = 0xffffffffu;
inline constexpr int kMaxLevels = 16;

// A directed edge of a level: edge k of `face` (corner k to corner k+1).
struct EdgeRef {
  std::uint32_t face = kNoIndex;
  std::uint8_t k = 0;
  bool valid() const { return face != kNoIndex; }
  friend bool operator==(EdgeRef, EdgeRef) = default;
};

class SemiRegularMesh {
 public:
  // Level 0 from a base mesh. InvalidMesh unless it is an oriented 2-manifold
  // (with or without boundary, any genus, one or several components) whose
  // every vertex is used and no face repeats a vertex.
  static Result<SemiRegularMesh> from_base(const TriangleMesh& base);

  // Number of levels that hold faces (1 + the depth J).
  int num_levels() const { return static_cast<int>(levels_.size()); }
  int depth() const { return num_levels() - 1; }
  std::size_t num_faces(int level) const { return levels_[level].corners.size(); }
  std::size_t num_vertices() const { return birth_.size(); }
  std::size_t num_base_vertices() const { return num_base_vertices_; }
  // Vertices born at level <= `level` (after canonicalize(): a prefix of ids).
  std::size_t num_vertices_up_to(int level) const;

  const Triangle& corners(int level, std::uint32_t f) const { return levels_[level].corners[f]; }
  // The face across edge k at the same level, or kNoIndex (a mesh boundary,
  // or a neighbour whose parent is not split).
  std::uint32_t neighbor(int level, std::uint32_t f, int k) const {
    std::uint32_t twin = levels_[level].twins[f][k];
    return twin == kNoIndex ? kNoIndex : twin >> 2;
  }
  bool is_boundary_edge(int level, std::uint32_t f, int k) const { return (levels_[level].boundary[f] >> k) & 1u; }
  bool is_split(int level, std::uint32_t f) const { return first_child(level, f) != kNoIndex; }
  std::uint32_t first_child(int level, std::uint32_t f) const {
    return level + 1 < num_levels() ? levels_[level].first_child[f] : kNoIndex;
  }
  std::uint32_t parent(int level, std::uint32_t f) const { return levels_[level].group_parent[f / 4]; }
  // The odd vertex on edge k of face f, or kNoIndex if the edge is not split.
  // (Inline: the hierarchy's hottest query, in the decoder's grow and extraction loops.)
  std::uint32_t midpoint(int level, std::uint32_t f, int k) const {
    std::uint32_t c = first_child(level, f);
    if (c != kNoIndex) return levels_[level + 1].corners[c + static_cast<std::uint32_t>(k)][1];
    const EdgeRef o = opposite(level, {f, static_cast<std::uint8_t>(k)});
    if (!o.valid()) return kNoIndex;
    c = first_child(level, o.face);
    return c == kNoIndex ? kNoIndex : levels_[level + 1].corners[c + o.k][1];
  }
  // The edge of the neighbour across edge e that runs the other way, or an
  // invalid ref.
  EdgeRef opposite(int level, EdgeRef e) const {
    std::uint32_t twin = levels_[level].twins[e.face][e.k];
    return twin == kNoIndex ? EdgeRef{} : EdgeRef{twin >> 2, static_cast<std::uint8_t>(twin & 3u)};
  }

  // Vertex properties.
  int birth_level(std::uint32_t v) const { return birth_[v]; }
  // For an odd vertex born at level j+1: the level-j edge it was born on.
  EdgeRef parent_edge(std::uint32_t v) const {
    std::uint32_t packed = parent_edge_[v - num_base_vertices_];
    return {packed >> 2, static_cast<std::uint8_t>(packed & 3u)};
  }
  bool is_boundary_vertex(std::uint32_t v) const { return vertex_flags_[v] & kBoundaryFlag; }
  // Number of incident edges (constant across levels: odd vertices have 6,
  // or 4 on the boundary).
  int valence(std::uint32_t v) const {
    return v < num_base_vertices_ ? base_valence_[v] : (is_boundary_vertex(v) ? 4 : 6);
  }

  // Faces around corner `corner` of face f at `level`, in counter-clockwise
  // order starting at f, returned in `out`. Returns true when the fan closes
  // (an interior vertex with all faces present).
  bool faces_around(int level, std::uint32_t f, int corner, std::vector<std::uint32_t>& out) const;

  // Refinement. split() splits face f of `level` (a no-op if already split),
  // first splitting coarser faces as the restriction invariant requires.
  void split(int level, std::uint32_t f);
  // Makes room for splitting `faces` more faces of `level` that create
  // `vertices` new vertices, so that a caller splitting a known batch leaves
  // the arrays at their size, without the up to 1/4 slack of split()'s own
  // growth. Splits the restriction adds (coarser faces) are not counted: they
  // only cost that growth. Creates the next level if it does not exist:
  // split at least one face of `level` next.
  void reserve_splits(int level, std::size_t faces, std::size_t vertices);
  // Splits every face down to `levels` levels of refinement.
  void split_uniformly(int levels);

  // Renumbers faces (parent order) and vertices (level by level), returning
  // the old-to-new vertex map; apply it to positions with permute_positions().
  std::vector<std::uint32_t> canonicalize();
  // positions[old_to_new[v]] takes positions[v], in place (cycle by cycle,
  // so that no second array sits beside the first); old_to_new is a
  // permutation of the positions' indices, as canonicalize() returns.
  static void permute_positions(std::vector<Vec3d>& positions, std::span<const std::uint32_t> old_to_new);

  // Split flags in canonical order (level by level, faces in index order,
  // levels 0..depth-1): the structure is determined by them and the base.
  std::vector<bool> split_flags() const;
  // Rebuilds a hierarchy from a base and split flags (as split_flags() gives).
  // CorruptStream if the flags are not closed under the restriction or run short.
  static Result<SemiRegularMesh> from_split_flags(const TriangleMesh& base_connectivity, const std::vector<bool>& flags,
                                                  int depth);

  // Edge trees. The canonical directed ref of an undirected edge of `level`
  // is its edge in the lower-indexed incident face. Children of a level-j
  // edge (a, b), in canonical order: [0] the half at a, [1] the half at b,
  // [2] the interior edge parallel to ab in the face left of a->b, [3] the
  // one in the face on the right (absent at the boundary). Missing children
  // (adaptive) are invalid refs.
  EdgeRef canonical_edge(int level, EdgeRef e) const;
  std::array<EdgeRef, 4> edge_children(int level, EdgeRef e) const;
  // All undirected edges of a level, as canonical refs, in face order.
  std::vector<EdgeRef> edges(int level) const;

  // Extraction. The adaptive mesh as a whole (all leaf faces), or cut at a
  // level (faces of that level and coarser leaves). Unsplit faces next to
  // split ones are closed red-green style (one, two or three odd vertices on
  // their edges give 2, 3 or 4 triangles), so there is no T-junction. The
  // adaptive extraction keeps vertex ids; the level cut keeps the vertices it
  // uses, in id order.
  TriangleMesh extract(std::span<const Vec3d> positions) const;
  // The same, taking over `positions` (no copy) and sizing the triangles
  // exactly (a counting pass), for callers that bound their peak memory.
  TriangleMesh extract(std::vector<Vec3d>&& positions) const;
  // The triangles extract() makes of leaf face f of `level` (f itself, or
  // its closure around the midpoints its neighbours' splits put on its
  // edges), appended to `out`. \pre f is not split.
  void leaf_triangles(int level, std::uint32_t f, std::vector<Triangle>& out) const {
    close_leaf(level, f, out, num_levels());
  }
  TriangleMesh extract_level(int level, std::span<const Vec3d> positions) const;

  // Bytes held by the hierarchy (not counting positions).
  std::size_t memory_bytes() const;

 private:
  static constexpr std::uint8_t kBoundaryFlag = 1;
  // Vertex flags bits 4..7: a level up to which every face around the vertex
  // is known to exist (ensure_ring's cache; 0: unknown). Levels < kMaxLevels = 16.
  static constexpr int kRingShift = 4;

  struct Level {
    detail::PodVector<Triangle> corners;
    detail::PodVector<std::array<std::uint32_t, 3>> twins;  // edge k's twin as face << 2 | k', or kNoIndex
    detail::PodVector<std::uint8_t> boundary;               // bit k: edge k lies on the mesh boundary
    detail::PodVector<std::uint32_t> first_child;           // sized lazily when the next level appears
    detail::PodVector<std::uint32_t> group_parent;          // level > 0: parent of faces 4g..4g+3
  };

  std::uint32_t new_vertex(int level, EdgeRef parent, bool boundary);
  void add_level();
  // Makes room for one more split into `level` (its four children), growing
  // its arrays together by 1/4 when one is full, instead of std::vector's
  // doubling of each: a hierarchy grown split by split (the decoder's, with
  // its node list beside it) would otherwise hold up to twice its size at
  // its peak. The copies cost about 4 times the final size (doubling: once),
  // a few milliseconds per 100K vertices.
  void make_room(int level);
  void shrink_to_fit();
  void ensure_ring(int level, std::uint32_t f, int corner);
  void close_leaf(int level, std::uint32_t f, std::vector<Triangle>& out, int max_level) const;
  void extract_into(std::vector<Triangle>& out) const;

  std::vector<Level> levels_;
  std::size_t num_base_vertices_ = 0;
  detail::PodVector<std::uint8_t> birth_;
  detail::PodVector<std::uint32_t> parent_edge_;  // odd vertices: face << 2 | k
  detail::PodVector<std::uint8_t> vertex_flags_;
  std::vector<std::uint16_t> base_valence_;
};

}  // namespace nmc
