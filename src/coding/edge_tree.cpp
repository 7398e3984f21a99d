// Edge trees independent of face numbering (see edge_tree.h).
#include "coding/edge_tree.h"

namespace nmc::detail {
namespace {
inline int next3(int k) { return k == 2 ? 0 : k + 1; }
inline int prev3(int k) { return k == 0 ? 2 : k - 1; }
inline std::uint32_t u(int k) { return static_cast<std::uint32_t>(k); }
inline std::uint8_t k8(int k) { return static_cast<std::uint8_t>(k); }
}  // namespace

EdgeRef tree_side(const SemiRegularMesh& mesh, int level, TreeEdge e, int side) {
  // The ref itself has its face on the left of its own direction.
  const bool own = (side == 0) != e.reversed;
  return own ? e.ref : mesh.opposite(level, e.ref);
}

TreeEdge tree_child(const SemiRegularMesh& mesh, int level, TreeEdge e, int slot) {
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
      if (cr != kNoIndex) return {{cr + 3, k8(next3(kr))}, false};
      return {};
  }
}

std::vector<TreeEdge> tree_roots(const SemiRegularMesh& mesh) {
  std::vector<TreeEdge> roots;
  for (EdgeRef e : mesh.edges(0)) roots.push_back({e, false});
  return roots;
}

}  // namespace nmc::detail
