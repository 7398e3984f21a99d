// Decoder-side reconstruction (see reconstruct.h).
#include "coding/reconstruct.h"

#include <algorithm>
#include <string>
#include <bit>

#include "coding/edge_tree.h"
#include "wavelet/stencil.h"

namespace nmc::detail {
namespace {

inline int next3(int k) { return k == 2 ? 0 : k + 1; }
inline int prev3(int k) { return k == 0 ? 2 : k - 1; }

Status corrupt(const std::string& m) { return {StatusCode::CorruptStream, "reconstruct: " + m}; }

std::uint64_t total_faces(const SemiRegularMesh& mesh) {
  std::uint64_t n = 0;
  for (int j = 0; j < mesh.num_levels(); ++j) n += mesh.num_faces(j);
  return n;
}

// The located tree edges of non-root nodes, by node key: open addressing
// with linear probing (key 0 marks an empty slot; level-0 keys are never
// stored), at most half full. One flat array instead of a node per entry.
class NodeMemo {
 public:
  const TreeEdge* find(std::uint64_t key) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = slot_of(key);; i = (i + 1) & mask_) {
      if (slots_[i].key == key) return &slots_[i].edge;
      if (slots_[i].key == 0) return nullptr;
    }
  }
  void insert(std::uint64_t key, TreeEdge edge) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    place(key, edge);
    ++size_;
  }

 private:
  struct Slot {
    std::uint64_t key = 0;
    TreeEdge edge;
  };
  std::size_t slot_of(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask_;
  }
  void place(std::uint64_t key, TreeEdge edge) {
    std::size_t i = slot_of(key);
    while (slots_[i].key != 0) i = (i + 1) & mask_;
    slots_[i] = {key, edge};
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    const std::size_t capacity = old.empty() ? 1024 : 2 * old.size();
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    shift_ = 64 - std::countr_zero(capacity);
    for (const Slot& slot : old)
      if (slot.key != 0) place(slot.key, slot.edge);
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0, mask_ = 0;
  int shift_ = 64;
};

// Grows a SemiRegularMesh so that tree nodes exist. Node refs stay valid
// while the mesh grows: split() appends faces and never renumbers.
class TreeGrower {
 public:
  TreeGrower(SemiRegularMesh& mesh, std::uint64_t max_faces) : mesh_(mesh), max_faces_(max_faces) {
    roots_ = tree_roots(mesh_);
  }

  // Makes the odd vertex of node (level, index) exist; returns it and the
  // tail of the node's directed edge.
  Result<std::pair<std::uint32_t, std::uint32_t>> make_vertex(int level, std::uint64_t index) {
    NMC_ASSIGN_OR_RETURN(TreeEdge e, locate(level, index));
    std::uint32_t v = tree_vertex(mesh_, level, e);
    if (v == kNoIndex) {
      NMC_RETURN_IF_ERROR(split_side(level, e, 0, /*or_other=*/true));
      v = tree_vertex(mesh_, level, e);
    }
    if (v == kNoIndex) return Status(StatusCode::Internal, "reconstruct: vertex not created");
    return std::pair{v, tree_tail(mesh_, level, e)};
  }

 private:
  // Splits the face on `side` of e (or, with or_other, the other face if
  // this one is missing).
  Status split_side(int level, TreeEdge e, int side, bool or_other) {
    EdgeRef s = tree_side(mesh_, level, e, side);
    if (!s.valid() && or_other) s = tree_side(mesh_, level, e, 1 - side);
    if (!s.valid()) return corrupt("a node needs a face beyond the mesh boundary");
    if (level + 1 >= kMaxLevels) return corrupt("node level out of range");
    if (!mesh_.is_split(level, s.face)) {
      if (++splits_ % 1024 == 0 && total_faces(mesh_) > max_faces_)
        return resource_limit("reconstruct: hierarchy exceeds the face limit");
      mesh_.split(level, s.face);
    }
    return ok_status();
  }

  Result<TreeEdge> locate(int level, std::uint64_t index) {
    if (level == 0) {
      if (index >= roots_.size()) return corrupt("root index out of range");
      return roots_[index];
    }
    const std::uint64_t key = node_key(level, index);
    if (const TreeEdge* known = memo_.find(key)) return *known;
    const int slot = static_cast<int>(index & 3u);
    const std::uint64_t parent = index >> 2;
    NMC_ASSIGN_OR_RETURN(TreeEdge p, locate(level - 1, parent));
    if (slot <= 1) {
      const EdgeRef l = tree_side(mesh_, level - 1, p, 0), r = tree_side(mesh_, level - 1, p, 1);
      const bool any = (l.valid() && mesh_.is_split(level - 1, l.face)) || (r.valid() && mesh_.is_split(level - 1, r.face));
      if (!any) NMC_RETURN_IF_ERROR(split_side(level - 1, p, 0, true));
    } else {
      const int side = slot - 2;
      NMC_RETURN_IF_ERROR(ensure_side(level - 1, parent, side));
      NMC_RETURN_IF_ERROR(split_side(level - 1, p, side, false));
    }
    TreeEdge c = tree_child(mesh_, level - 1, p, slot);
    if (!c.valid()) return Status(StatusCode::Internal, "reconstruct: child not created");
    memo_.insert(key, c);
    return c;
  }

  // Makes the face on `side` of node (level, index) exist.
  Status ensure_side(int level, std::uint64_t index, int side) {
    NMC_ASSIGN_OR_RETURN(TreeEdge e, locate(level, index));
    if (tree_side(mesh_, level, e, side).valid()) return ok_status();
    if (level == 0) return corrupt("a node needs a face beyond the mesh boundary");
    const int slot = static_cast<int>(index & 3u);
    // Slots 2 and 3 lie inside one split face: both their faces exist. The
    // halves run along the parent: their missing side is a child of the
    // parent's face on the same side.
    if (slot >= 2) return Status(StatusCode::Internal, "reconstruct: interior child without a face");
    const std::uint64_t parent = index >> 2;
    NMC_RETURN_IF_ERROR(ensure_side(level - 1, parent, side));
    NMC_ASSIGN_OR_RETURN(TreeEdge p, locate(level - 1, parent));
    NMC_RETURN_IF_ERROR(split_side(level - 1, p, side, false));
    if (!tree_side(mesh_, level, e, side).valid()) return Status(StatusCode::Internal, "reconstruct: side not created");
    return ok_status();
  }

  SemiRegularMesh& mesh_;
  std::uint64_t max_faces_;
  std::vector<TreeEdge> roots_;
  NodeMemo memo_;
  std::uint64_t splits_ = 0;
};

// True when every level face around corner c of face f exists (the fan is
// closed or ends at mesh boundary edges): the Butterfly stencils of f's
// edges are then available.
bool ring_complete(const SemiRegularMesh& mesh, int level, std::uint32_t f, int c) {
  const std::uint32_t v = mesh.corners(level, f)[static_cast<std::size_t>(c)];
  auto corner_of = [&](std::uint32_t g) {
    const Triangle& t = mesh.corners(level, g);
    return t[0] == v ? 0 : (t[1] == v ? 1 : 2);
  };
  std::uint32_t h = f;
  int ch = c;
  for (int guard = 0; guard < 4096; ++guard) {  // counter-clockwise, across the edge entering v
    const int k = prev3(ch);
    const std::uint32_t g = mesh.neighbor(level, h, k);
    if (g == kNoIndex) {
      if (!mesh.is_boundary_edge(level, h, k)) return false;
      break;
    }
    if (g == f) return true;
    h = g;
    ch = corner_of(g);
  }
  h = f;
  ch = c;
  for (int guard = 0; guard < 4096; ++guard) {  // clockwise, across the edge leaving v
    const std::uint32_t g = mesh.neighbor(level, h, ch);
    if (g == kNoIndex) return mesh.is_boundary_edge(level, h, ch);
    h = g;
    ch = corner_of(g);
  }
  return false;
}

// Flatness refinement with zero details. Positions of new vertices are
// Butterfly predictions (only used for the decisions; the final positions
// come from the inverse transform of the chosen wavelet).
Status refine_by_flatness(SemiRegularMesh& mesh, std::vector<Vec3d>& positions, const ReconstructionInput& in) {
  if (in.flatness_abs <= 0) return ok_status();
  Stencil scratch;
  std::vector<std::uint32_t> marked;
  const int top = std::min(in.max_level, kMaxLevels - 1);
  for (int level = 0; level < top && level < mesh.num_levels(); ++level) {
    marked.clear();
    const auto n = static_cast<std::uint32_t>(mesh.num_faces(level));
    for (std::uint32_t f = 0; f < n; ++f) {
      if (mesh.is_split(level, f)) continue;
      if (!ring_complete(mesh, level, f, 0) || !ring_complete(mesh, level, f, 1) || !ring_complete(mesh, level, f, 2))
        continue;
      double offset = 0;
      const Triangle& t = mesh.corners(level, f);
      for (int k = 0; k < 3; ++k) {
        const Vec3d p = butterfly_predict(mesh, level, {f, static_cast<std::uint8_t>(k)}, positions, scratch);
        const Vec3d mid = 0.5 * (positions[t[static_cast<std::size_t>(k)]] + positions[t[static_cast<std::size_t>(next3(k))]]);
        offset = std::max(offset, norm(p - mid));
      }
      if (offset > in.flatness_abs) marked.push_back(f);
    }
    if (marked.empty()) continue;
    if (total_faces(mesh) + 4 * static_cast<std::uint64_t>(marked.size()) * 2 > in.max_faces) break;
    const std::size_t before = mesh.num_vertices();
    for (std::uint32_t f : marked) mesh.split(level, f);
    positions.resize(mesh.num_vertices());
    for (std::size_t v = before; v < mesh.num_vertices(); ++v) {
      const auto vid = static_cast<std::uint32_t>(v);
      positions[v] = butterfly_predict(mesh, mesh.birth_level(vid) - 1, mesh.parent_edge(vid), positions, scratch);
    }
  }
  return ok_status();
}

}  // namespace

Result<Reconstruction> reconstruct(ReconstructionInput in) {
  if (in.base == nullptr) return Status(StatusCode::Internal, "reconstruct: no base");
  TriangleMesh base_connectivity;
  base_connectivity.triangles = in.base->triangles;
  base_connectivity.positions.resize(in.base->positions.size());
  NMC_ASSIGN_OR_RETURN(SemiRegularMesh mesh, SemiRegularMesh::from_base(base_connectivity));
  const std::size_t v0 = mesh.num_base_vertices();

  // Phase A: the structure the coefficients need.
  // collect_values() already yields key order; sort only other inputs.
  auto by_key = [](const NodeValue& a, const NodeValue& b) { return a.key < b.key; };
  if (!std::is_sorted(in.nodes.begin(), in.nodes.end(), by_key)) std::sort(in.nodes.begin(), in.nodes.end(), by_key);
  struct VertexValue {
    std::uint32_t vertex, tail;
    Vec3d value;
  };
  std::vector<VertexValue> vertex_values;
  vertex_values.reserve(in.nodes.size());
  {
    TreeGrower grower(mesh, in.max_faces);
    for (const NodeValue& node : in.nodes) {
      const int level = key_level(node.key);
      if (level >= kMaxLevels - 1) return corrupt("node level out of range");
      NMC_ASSIGN_OR_RETURN(auto vt, grower.make_vertex(level, key_index(node.key)));
      vertex_values.push_back({vt.first, vt.second, node.value});
    }
  }
  if (total_faces(mesh) > in.max_faces) return resource_limit("reconstruct: hierarchy exceeds the face limit");
  std::vector<std::uint32_t> map1 = mesh.canonicalize();
  WaveletCoefficients coefficients;
  coefficients.scale = in.base->positions;
  auto fill_details = [&](const std::vector<std::uint32_t>& old_to_new) {
    coefficients.details.assign(mesh.num_vertices() - v0, Vec3d{});
    for (const VertexValue& vv : vertex_values) {
      const std::uint32_t v = old_to_new[vv.vertex];
      const double sign = frame_sign(mesh, v, old_to_new[vv.tail]);
      coefficients.details[v - v0] = {vv.value.x, sign * vv.value.y, sign * vv.value.z};
    }
  };
  fill_details(map1);
  std::vector<Vec3d> positions = inverse_transform(mesh, coefficients, in.transform);

  // Phase B: flatness, with zero details.
  if (in.flatness_abs > 0 && in.max_level > 0) {
    const std::size_t before = mesh.num_vertices();
    NMC_RETURN_IF_ERROR(refine_by_flatness(mesh, positions, in));
    if (mesh.num_vertices() != before) {
      for (VertexValue& vv : vertex_values) {
        vv.vertex = map1[vv.vertex];
        vv.tail = map1[vv.tail];
      }
      std::vector<std::uint32_t> map2 = mesh.canonicalize();
      fill_details(map2);
      positions = inverse_transform(mesh, coefficients, in.transform);
    }
  }
  Reconstruction out;
  out.hierarchy_vertices = mesh.num_vertices();
  out.depth = mesh.depth();
  out.mesh = mesh.extract(positions);
  return out;
}

}  // namespace nmc::detail
