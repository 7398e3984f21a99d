// SemiRegularMesh: construction, restricted adaptive refinement, canonical
// numbering, edge trees and crack-free extraction. See the header for the
// layout and the invariants.
#include "mesh/semi_regular_mesh.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <string>
#include <unordered_map>
#include <utility>

#include "mesh/edge_key.h"

namespace nmc {
namespace {

inline int next(int k) { return k == 2 ? 0 : k + 1; }
inline int prev(int k) { return k == 0 ? 2 : k - 1; }

}  // namespace

Result<SemiRegularMesh> SemiRegularMesh::from_base(const TriangleMesh& base) {
  const std::size_t nv = base.positions.size(), nf = base.triangles.size();
  if (nf == 0) return invalid_mesh("base mesh has no face");
  if (nv >= (std::size_t{1} << 31) || nf >= (std::size_t{1} << 29)) return resource_limit("base mesh too large");
  SemiRegularMesh mesh;
  mesh.num_base_vertices_ = nv;
  Level level0;
  level0.corners.assign(base.triangles.begin(), base.triangles.end());
  level0.twins.assign(nf, {kNoIndex, kNoIndex, kNoIndex});
  level0.boundary.assign(nf, 0);

  std::unordered_map<std::uint64_t, std::uint32_t> halfedge;  // (a, b) -> f * 3 + k
  halfedge.reserve(nf * 3);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Triangle& t = base.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= nv) return invalid_mesh("base face " + std::to_string(f) + ": index out of range");
      if (t[k] == t[next(k)])
        return invalid_mesh("base face " + std::to_string(f) + " repeats vertex " + std::to_string(t[k]));
      auto [it, inserted] =
          halfedge.emplace(directed_edge_key(t[k], t[next(k)]), f * 3 + static_cast<std::uint32_t>(k));
      if (!inserted)
        return invalid_mesh("base mesh: edge (" + std::to_string(t[k]) + ", " + std::to_string(t[next(k)]) +
                            ") is used twice in the same direction (non-manifold or inconsistently oriented)");
    }
  }
  std::vector<std::uint32_t> edge_count(nv, 0), boundary_edges(nv, 0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Triangle& t = base.triangles[f];
    for (int k = 0; k < 3; ++k) {
      auto it = halfedge.find(directed_edge_key(t[next(k)], t[k]));
      if (it != halfedge.end()) {
        level0.twins[f][k] = (it->second / 3) << 2 | (it->second % 3);
        ++edge_count[t[k]];  // each interior edge counted once per endpoint over the two faces
      } else {
        level0.boundary[f] |= static_cast<std::uint8_t>(1u << k);
        ++edge_count[t[k]];
        ++edge_count[t[next(k)]];
        ++boundary_edges[t[k]];
        ++boundary_edges[t[next(k)]];
      }
    }
  }
  mesh.levels_.push_back(std::move(level0));
  mesh.birth_.assign(nv, 0);
  mesh.vertex_flags_.assign(nv, 0);
  mesh.base_valence_.assign(nv, 0);
  // Valence and vertex manifoldness: the faces around each vertex must form
  // one fan (closed, or open with two boundary edges).
  std::vector<std::uint32_t> any_face(nv, kNoIndex);
  std::vector<std::uint8_t> any_corner(nv, 0);
  std::vector<std::uint32_t> face_count(nv, 0);
  for (std::uint32_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t v = base.triangles[f][k];
      ++face_count[v];
      if (any_face[v] == kNoIndex || (mesh.levels_[0].boundary[f] >> k & 1u)) {
        any_face[v] = f;  // prefer a face whose edge k starts the boundary fan
        any_corner[v] = static_cast<std::uint8_t>(k);
      }
    }
  std::vector<std::uint32_t> fan;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (any_face[v] == kNoIndex)
      return invalid_mesh("base mesh: vertex " + std::to_string(v) + " is not used by any face");
    if (boundary_edges[v] != 0 && boundary_edges[v] != 2)
      return invalid_mesh("base mesh: vertex " + std::to_string(v) + " is non-manifold (several boundary fans)");
    mesh.faces_around(0, any_face[v], any_corner[v], fan);
    if (fan.size() != face_count[v])
      return invalid_mesh("base mesh: vertex " + std::to_string(v) + " is non-manifold (its faces form several fans)");
    if (edge_count[v] > 1000) return invalid_mesh("base mesh: vertex " + std::to_string(v) + " has valence over 1000");
    mesh.base_valence_[v] = static_cast<std::uint16_t>(boundary_edges[v] ? face_count[v] + 1 : face_count[v]);
    if (boundary_edges[v]) mesh.vertex_flags_[v] |= kBoundaryFlag;
  }
  return mesh;
}

std::size_t SemiRegularMesh::num_vertices_up_to(int level) const {
  std::size_t count = 0;
  for (std::uint8_t b : birth_) count += b <= level;
  return count;
}

bool SemiRegularMesh::faces_around(int level, std::uint32_t f, int corner, std::vector<std::uint32_t>& out) const {
  out.clear();
  const Level& lv = levels_[level];
  // Counter-clockwise: across the edge entering v (corner-1 -> corner); its
  // twin leaves v, so its index is v's corner in the next face.
  std::uint32_t h = f;
  int c = corner;
  while (true) {
    out.push_back(h);
    std::uint32_t twin = lv.twins[h][prev(c)];
    if (twin == kNoIndex) break;
    if ((twin >> 2) == f) return true;
    h = twin >> 2;
    c = static_cast<int>(twin & 3u);
    if (out.size() > 4096) return false;  // defensive: never loops on corrupt adjacency
  }
  // Open fan: continue clockwise from f across the edge leaving v; its twin
  // enters v, so v is at the twin's next corner. Those faces are appended,
  // then reversed and rotated to the front (no second buffer).
  const std::size_t ccw = out.size();
  h = f;
  c = corner;
  while (true) {
    std::uint32_t twin = lv.twins[h][c];
    if (twin == kNoIndex) break;
    h = twin >> 2;
    c = next(static_cast<int>(twin & 3u));
    out.push_back(h);
    if (out.size() - ccw > 4096) break;
  }
  std::reverse(out.begin() + static_cast<std::ptrdiff_t>(ccw), out.end());
  std::rotate(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(ccw), out.end());
  return false;
}

void SemiRegularMesh::make_room(int level) {
  Level& lv = levels_[level];
  const bool has_children = level + 1 < num_levels();
  if (lv.corners.size() + 4 <= lv.corners.capacity() && lv.group_parent.size() + 1 <= lv.group_parent.capacity() &&
      (!has_children || lv.corners.size() + 4 <= lv.first_child.capacity()))
    return;
  const std::size_t target = lv.corners.size() + std::max<std::size_t>(lv.corners.size() / 4, 64);
  lv.corners.reserve(target);
  lv.twins.reserve(target);
  lv.boundary.reserve(target);
  lv.group_parent.reserve(target / 4 + 1);
  if (has_children) lv.first_child.reserve(target);
}

std::uint32_t SemiRegularMesh::new_vertex(int level, EdgeRef parent, bool boundary) {
  if (birth_.size() == birth_.capacity()) {  // grow by 1/4 (see make_room)
    const std::size_t extra = std::max<std::size_t>(birth_.size() / 4, 64);
    birth_.reserve(birth_.size() + extra);
    parent_edge_.reserve(parent_edge_.size() + extra);
    vertex_flags_.reserve(vertex_flags_.size() + extra);
  }
  auto v = static_cast<std::uint32_t>(birth_.size());
  birth_.push_back(static_cast<std::uint8_t>(level));
  parent_edge_.push_back(parent.face << 2 | parent.k);
  vertex_flags_.push_back(boundary ? kBoundaryFlag : 0);
  return v;
}

// Makes every face of `level` around corner `corner` of face f exist.
void SemiRegularMesh::ensure_ring(int level, std::uint32_t f, int corner) {
  if (level == 0) return;
  const std::uint32_t v = levels_[level].corners[f][corner];
  // Faces are never removed, so once every level face around v exists the
  // call is a no-op for this level and all coarser ones (their parents are
  // split): the highest such level is cached in v's flags.
  if ((vertex_flags_[v] >> kRingShift) >= level) return;
  const std::uint32_t p = parent(level, f);
  if (birth_[v] < level) {
    // v is even: f is p's corner child at v, and the faces of `level` around
    // v are the corner children of the faces of level-1 around v. p is split,
    // so by the restriction invariant every level-1 face around v already
    // exists (no recursion needed) and `ring` is the whole fan.
    const int pc = static_cast<int>(f - levels_[level - 1].first_child[p]);
    // One scratch fan per level: split(level-1, ...) below only recurses into
    // coarser levels, so it never reuses this level's buffer.
    thread_local std::array<std::vector<std::uint32_t>, kMaxLevels> rings;
    std::vector<std::uint32_t>& ring = rings[static_cast<std::size_t>(level - 1)];
    faces_around(level - 1, p, pc, ring);
    for (std::uint32_t h : ring) split(level - 1, h);
  } else {
    // v is odd, born on a level-1 edge: both faces of that edge must be split.
    EdgeRef e = parent_edge(v);
    std::uint32_t g = neighbor(level - 1, e.face, e.k);
    if (g != kNoIndex) split(level - 1, g);
  }
  vertex_flags_[v] = static_cast<std::uint8_t>((vertex_flags_[v] & kBoundaryFlag) | (level << kRingShift));
}

void SemiRegularMesh::split(int level, std::uint32_t f) {
  if (is_split(level, f)) return;
  for (int corner = 0; corner < 3; ++corner) ensure_ring(level, f, corner);
  if (level + 1 >= kMaxLevels) return;  // programmer error guarded: no deeper level exists
  if (level + 1 == num_levels()) add_level();
  Level& cur = levels_[level];
  Level& nxt = levels_[level + 1];
  make_room(level + 1);
  const Triangle v = cur.corners[f];
  std::array<std::uint32_t, 3> m{};
  for (int k = 0; k < 3; ++k) {
    m[k] = midpoint(level, f, k);
    if (m[k] == kNoIndex) m[k] = new_vertex(level + 1, {f, static_cast<std::uint8_t>(k)}, (cur.boundary[f] >> k) & 1u);
  }
  const auto c = static_cast<std::uint32_t>(nxt.corners.size());
  cur.first_child[f] = c;
  nxt.group_parent.push_back(f);
  const std::uint8_t b = cur.boundary[f];
  auto pack = [](std::uint32_t face, int k) { return face << 2 | static_cast<std::uint32_t>(k); };
  for (int k = 0; k < 3; ++k) {
    nxt.corners.push_back({v[k], m[k], m[prev(k)]});
    // Edge 0 lies on parent edge k, edge 2 on parent edge k-1; edge 1 is interior.
    nxt.boundary.push_back(static_cast<std::uint8_t>(((b >> k) & 1u) | (((b >> prev(k)) & 1u) << 2)));
    // Edge 1 (m_k, m_{k-1}) is the twin of the centre's edge k-1 (m_{k-1}, m_k).
    nxt.twins.push_back({kNoIndex, pack(c + 3, prev(k)), kNoIndex});
  }
  nxt.corners.push_back({m[0], m[1], m[2]});
  nxt.boundary.push_back(0);
  // Centre edge j (m_j, m_{j+1}) is the twin of child j+1's edge 1.
  nxt.twins.push_back({pack(c + 1, 1), pack(c + 2, 1), pack(c + 0, 1)});
  if (nxt.first_child.size() < nxt.corners.size() && level + 2 < num_levels())
    nxt.first_child.resize(nxt.corners.size(), kNoIndex);
  // Link with the children of split neighbours: f's child k (edge 0 = a->m)
  // meets the neighbour's child k'+1 (edge 2 = m->a), and f's child k+1
  // (edge 2 = m->b) meets the neighbour's child k' (edge 0 = b->m).
  for (int k = 0; k < 3; ++k) {
    EdgeRef o = opposite(level, {f, static_cast<std::uint8_t>(k)});
    if (!o.valid()) continue;
    std::uint32_t gc = cur.first_child[o.face];
    if (gc == kNoIndex) continue;
    std::uint32_t mine_a = c + static_cast<std::uint32_t>(k), mine_b = c + static_cast<std::uint32_t>(next(k));
    std::uint32_t theirs_a = gc + static_cast<std::uint32_t>(next(o.k)), theirs_b = gc + o.k;
    nxt.twins[mine_a][0] = pack(theirs_a, 2);
    nxt.twins[theirs_a][2] = pack(mine_a, 0);
    nxt.twins[mine_b][2] = pack(theirs_b, 0);
    nxt.twins[theirs_b][0] = pack(mine_b, 2);
  }
}

void SemiRegularMesh::add_level() {
  // first_child follows corners from now on: give it corners' room, so that
  // faces the restriction adds to this level later do not double it.
  levels_.back().first_child.reserve(levels_.back().corners.capacity());
  levels_.back().first_child.assign(levels_.back().corners.size(), kNoIndex);
  levels_.emplace_back();
}

void SemiRegularMesh::reserve_splits(int level, std::size_t faces, std::size_t vertices) {
  if (faces == 0 || level + 1 >= kMaxLevels) return;
  if (level + 1 == num_levels()) add_level();
  auto grow = [](auto& v, std::size_t extra) { v.reserve(v.size() + extra); };
  Level& nxt = levels_[level + 1];
  grow(nxt.corners, 4 * faces);
  grow(nxt.twins, 4 * faces);
  grow(nxt.boundary, 4 * faces);
  grow(nxt.group_parent, faces);
  if (level + 2 < num_levels()) grow(nxt.first_child, 4 * faces);
  grow(birth_, vertices);
  grow(parent_edge_, vertices);
  grow(vertex_flags_, vertices);
}

void SemiRegularMesh::split_uniformly(int levels) {
  for (int level = 0; level < levels; ++level) {
    const auto n = static_cast<std::uint32_t>(levels_[level].corners.size());
    for (std::uint32_t f = 0; f < n; ++f) split(level, f);
  }
}

std::vector<bool> SemiRegularMesh::split_flags() const {
  std::vector<bool> flags;
  for (int level = 0; level + 1 < num_levels(); ++level)
    for (std::uint32_t f = 0; f < num_faces(level); ++f) flags.push_back(is_split(level, f));
  return flags;
}

std::vector<std::uint32_t> SemiRegularMesh::canonicalize() {
  // The numbering a rebuild from the base would give, splitting level by
  // level in the new face order, computed by permuting each level's arrays
  // in place (the temporary memory is a few index arrays, 4 B per vertex and
  // per face of one level, far below a second hierarchy):
  // - level 0 keeps its order; the faces of level j+1 are the children of
  //   the split faces of level j in their new order, four per parent;
  // - the odd vertices born at level j+1 are numbered as the split faces of
  //   level j are visited in new order, edges k = 0, 1, 2, each the first
  //   time it is seen (a rebuild creates it when the first of its two faces
  //   splits), and that face's edge becomes its parent edge;
  // - twins, corners and parents are the old ones renumbered: the rebuild
  //   has the same faces, adjacency and corner order.
  const std::size_t nv = num_vertices(), v0 = num_base_vertices_;
  std::vector<std::uint32_t> old_to_new(nv, kNoIndex);
  for (std::uint32_t v = 0; v < v0; ++v) old_to_new[v] = v;
  detail::PodVector<std::uint32_t> new_parent_edge;
  new_parent_edge.assign(nv - v0, kNoIndex);
  auto next_vertex = static_cast<std::uint32_t>(v0);
  std::vector<std::uint32_t> old_face(num_faces(0)), new_face, next_old;
  std::vector<bool> visited;
  for (std::uint32_t f = 0; f < old_face.size(); ++f) old_face[f] = f;
  for (int level = 0; level < num_levels(); ++level) {
    Level& lv = levels_[static_cast<std::size_t>(level)];
    const auto n = static_cast<std::uint32_t>(lv.corners.size());
    new_face.assign(n, kNoIndex);
    for (std::uint32_t f = 0; f < n; ++f) new_face[old_face[f]] = f;
    // Renumber the values in the old order, then permute the face arrays
    // cycle by cycle (new face f takes old face old_face[f]): a copy of the
    // finest level's arrays would be the decoder's peak.
    for (Triangle& t : lv.corners)
      for (std::uint32_t& v : t) v = old_to_new[v];
    for (auto& t : lv.twins)
      for (std::uint32_t& e : t) e = e == kNoIndex ? kNoIndex : (new_face[e >> 2] << 2 | (e & 3u));
    const bool has_children = level + 1 < num_levels();
    visited.assign(n, false);
    for (std::uint32_t f = 0; f < n; ++f) {
      if (visited[f]) continue;
      const Triangle corners = lv.corners[f];
      const std::array<std::uint32_t, 3> twins = lv.twins[f];
      const std::uint8_t boundary = lv.boundary[f];
      const std::uint32_t child = has_children ? lv.first_child[f] : kNoIndex;
      std::uint32_t j = f;
      for (;;) {
        visited[j] = true;
        const std::uint32_t k = old_face[j];
        if (k == f) break;
        lv.corners[j] = lv.corners[k];
        lv.twins[j] = lv.twins[k];
        lv.boundary[j] = lv.boundary[k];
        if (has_children) lv.first_child[j] = lv.first_child[k];
        j = k;
      }
      lv.corners[j] = corners;
      lv.twins[j] = twins;
      lv.boundary[j] = boundary;
      if (has_children) lv.first_child[j] = child;
    }
    if (!has_children) {
      lv.first_child.clear();  // the finest level has no children (as after a rebuild)
      break;
    }
    Level& nxt = levels_[static_cast<std::size_t>(level) + 1];
    // first_child now holds, per new face, its old first child.
    detail::PodVector<std::uint32_t> group_parent;
    group_parent.reserve(nxt.corners.size() / 4);
    next_old.clear();
    next_old.reserve(nxt.corners.size());
    for (std::uint32_t f = 0; f < n; ++f) {
      const std::uint32_t oc = lv.first_child[f];
      if (oc == kNoIndex) continue;
      lv.first_child[f] = static_cast<std::uint32_t>(next_old.size());
      group_parent.push_back(f);
      for (std::uint32_t j = 0; j < 4; ++j) next_old.push_back(oc + j);
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t m = nxt.corners[oc + static_cast<std::uint32_t>(k)][1];
        if (old_to_new[m] != kNoIndex) continue;
        old_to_new[m] = next_vertex;
        new_parent_edge[next_vertex - v0] = f << 2 | static_cast<std::uint32_t>(k);
        ++next_vertex;
      }
    }
    nxt.group_parent = std::move(group_parent);
    old_face.swap(next_old);
  }
  {
    detail::PodVector<std::uint8_t> birth, flags;
    birth.resize(nv);
    flags.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      birth[old_to_new[v]] = birth_[v];
      flags[old_to_new[v]] = vertex_flags_[v];
    }
    birth_ = std::move(birth);
    vertex_flags_ = std::move(flags);
  }
  parent_edge_ = std::move(new_parent_edge);
  shrink_to_fit();
  return old_to_new;
}

void SemiRegularMesh::permute_positions(std::vector<Vec3d>& positions, std::span<const std::uint32_t> old_to_new) {
  std::vector<bool> done(positions.size(), false);
  for (std::size_t start = 0; start < positions.size(); ++start) {
    if (done[start]) continue;
    Vec3d carry = positions[start];
    std::size_t j = start;
    do {
      const std::size_t k = old_to_new[j];
      assert(k < positions.size() && !done[k]);  // a permutation
      std::swap(carry, positions[k]);
      done[k] = true;
      j = k;
    } while (j != start);
  }
}

Result<SemiRegularMesh> SemiRegularMesh::from_split_flags(const TriangleMesh& base_connectivity,
                                                          const std::vector<bool>& flags, int depth) {
  if (depth < 0 || depth >= kMaxLevels) return Status(StatusCode::CorruptStream, "depth out of range");
  NMC_ASSIGN_OR_RETURN(SemiRegularMesh mesh, from_base(base_connectivity));
  std::size_t next_flag = 0;
  for (int level = 0; level < depth; ++level) {
    const auto n = static_cast<std::uint32_t>(mesh.num_faces(level));
    if (flags.size() - next_flag < n)
      return Status(StatusCode::CorruptStream, "split flags run short at level " + std::to_string(level));
    for (std::uint32_t f = 0; f < n; ++f)
      if (flags[next_flag + f]) mesh.split(level, f);
    next_flag += n;
  }
  // The restriction may have split faces that were not flagged (and so
  // shifted the later flags): valid flags are closed, and reproduce exactly.
  if (mesh.depth() != depth || mesh.split_flags() != flags)
    return Status(StatusCode::CorruptStream, "split flags are not closed under the refinement restriction");
  return mesh;
}

EdgeRef SemiRegularMesh::canonical_edge(int level, EdgeRef e) const {
  EdgeRef o = opposite(level, e);
  return (o.valid() && o.face < e.face) ? o : e;
}

std::array<EdgeRef, 4> SemiRegularMesh::edge_children(int level, EdgeRef e) const {
  std::array<EdgeRef, 4> out{};
  if (level + 1 >= num_levels()) return out;
  const EdgeRef o = opposite(level, e);
  const std::uint32_t fc = first_child(level, e.face);
  const std::uint32_t gc = o.valid() ? first_child(level, o.face) : kNoIndex;
  const int k = e.k;
  if (fc != kNoIndex) {
    out[0] = {fc + static_cast<std::uint32_t>(k), 0};        // a -> m
    out[1] = {fc + static_cast<std::uint32_t>(next(k)), 2};  // m -> b
    out[2] = {fc + static_cast<std::uint32_t>(prev(k)), 1};  // parallel to ab, left face
  } else if (gc != kNoIndex) {
    out[0] = {gc + static_cast<std::uint32_t>(next(o.k)), 2};  // m -> a, same edge
    out[1] = {gc + o.k, 0};                                    // b -> m
  }
  if (gc != kNoIndex) out[3] = {gc + 3, static_cast<std::uint8_t>(next(o.k))};  // centre edge, right face
  for (EdgeRef& child : out)
    if (child.valid()) child = canonical_edge(level + 1, child);
  return out;
}

std::vector<EdgeRef> SemiRegularMesh::edges(int level) const {
  std::vector<EdgeRef> out;
  for (std::uint32_t f = 0; f < num_faces(level); ++f)
    for (int k = 0; k < 3; ++k) {
      EdgeRef e{f, static_cast<std::uint8_t>(k)};
      if (canonical_edge(level, e) == e) out.push_back(e);
    }
  return out;
}

// Closes a leaf face against split neighbours (at most one odd vertex per
// edge, by the restriction invariant), considering odd vertices born at
// levels <= max_level only.
void SemiRegularMesh::close_leaf(int level, std::uint32_t f, std::vector<Triangle>& out, int max_level) const {
  const Triangle& v = levels_[level].corners[f];
  std::array<std::uint32_t, 3> m{};
  int count = 0, first = -1;
  for (int k = 0; k < 3; ++k) {
    m[k] = level < max_level ? midpoint(level, f, k) : kNoIndex;
    if (m[k] != kNoIndex) {
      ++count;
      if (first < 0) first = k;
    }
  }
  if (count == 0) {
    out.push_back(v);
  } else if (count == 3) {
    for (int k = 0; k < 3; ++k) out.push_back({v[k], m[k], m[prev(k)]});
    out.push_back({m[0], m[1], m[2]});
  } else if (count == 1) {
    const int k = first;
    out.push_back({v[k], m[k], v[prev(k)]});
    out.push_back({m[k], v[next(k)], v[prev(k)]});
  } else {
    // Two split edges k and k+1 (edge k+2 whole).
    int k = 0;
    while (!(m[k] != kNoIndex && m[next(k)] != kNoIndex)) ++k;
    const int k1 = next(k), k2 = prev(k);
    out.push_back({m[k], v[k1], m[k1]});
    out.push_back({v[k], m[k], m[k1]});
    out.push_back({v[k], m[k1], v[k2]});
  }
}

void SemiRegularMesh::extract_into(std::vector<Triangle>& out) const {
  for (int level = 0; level < num_levels(); ++level)
    for (std::uint32_t f = 0; f < num_faces(level); ++f)
      if (!is_split(level, f)) close_leaf(level, f, out, num_levels());
}

TriangleMesh SemiRegularMesh::extract(std::span<const Vec3d> positions) const {
  TriangleMesh mesh;
  mesh.positions.assign(positions.begin(), positions.end());
  extract_into(mesh.triangles);
  return mesh;
}

TriangleMesh SemiRegularMesh::extract(std::vector<Vec3d>&& positions) const {
  // The extracted mesh is a crack-free triangulation of the base's surface
  // that uses every vertex, so Euler's formula gives its size: with
  // 3F = 2E - B and V - E + F = chi, F = 2V - 2 chi - B, where B (boundary
  // edges) is the number of boundary vertices (the boundary is a union of
  // cycles) and chi = V0 - E0 + F0 is the base's Euler characteristic. A
  // hint only: the output does not depend on it.
  std::int64_t boundary = 0, base_boundary_edges = 0;
  for (std::uint8_t flags : vertex_flags_) boundary += flags & kBoundaryFlag;
  for (std::uint8_t bits : levels_[0].boundary) base_boundary_edges += std::popcount(static_cast<unsigned>(bits));
  const auto f0 = static_cast<std::int64_t>(num_faces(0));
  const std::int64_t e0 = (3 * f0 + base_boundary_edges) / 2;
  const std::int64_t chi = static_cast<std::int64_t>(num_base_vertices_) - e0 + f0;
  const std::int64_t count = 2 * static_cast<std::int64_t>(num_vertices()) - 2 * chi - boundary;
  TriangleMesh mesh;
  mesh.positions = std::move(positions);
  if (count > 0) mesh.triangles.reserve(static_cast<std::size_t>(count));
  extract_into(mesh.triangles);
  return mesh;
}

TriangleMesh SemiRegularMesh::extract_level(int level, std::span<const Vec3d> positions) const {
  std::vector<Triangle> triangles;
  for (int l = 0; l <= level && l < num_levels(); ++l)
    for (std::uint32_t f = 0; f < num_faces(l); ++f)
      if (l == level || !is_split(l, f)) close_leaf(l, f, triangles, level);
  std::vector<std::uint32_t> remap(positions.size(), kNoIndex);
  TriangleMesh mesh;
  for (const Triangle& t : triangles)
    for (std::uint32_t v : t) remap[v] = 0;  // mark as used; numbered below in id order
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] != kNoIndex) {
      remap[v] = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back(positions[v]);
    }
  for (Triangle& t : triangles)
    for (std::uint32_t& v : t) v = remap[v];
  mesh.triangles = std::move(triangles);
  return mesh;
}

void SemiRegularMesh::shrink_to_fit() {
  // shrink_to_fit() copies into a new buffer while the old one is alive: for
  // a small slack (a close reservation, reserve_splits) that transient costs
  // more than the slack it frees, so only slack over 1/8 of the size is
  // given back.
  auto trim = [](auto& v) {
    if (v.capacity() - v.size() > v.size() / 8) v.shrink_to_fit();
  };
  for (Level& lv : levels_) {
    trim(lv.corners);
    trim(lv.twins);
    trim(lv.boundary);
    trim(lv.first_child);
    trim(lv.group_parent);
  }
  trim(birth_);
  trim(parent_edge_);
  trim(vertex_flags_);
}

std::size_t SemiRegularMesh::memory_bytes() const {
  std::size_t bytes = 0;
  for (const Level& lv : levels_)
    bytes += lv.corners.capacity() * sizeof(Triangle) + lv.twins.capacity() * sizeof(lv.twins[0]) +
             lv.boundary.capacity() + lv.first_child.capacity() * 4 + lv.group_parent.capacity() * 4;
  bytes += birth_.capacity() + parent_edge_.capacity() * 4 + vertex_flags_.capacity() + base_valence_.capacity() * 2;
  return bytes;
}

}  // namespace nmc
