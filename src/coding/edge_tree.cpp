// Edge trees independent of face numbering (see edge_tree.h).
#include "coding/edge_tree.h"

namespace nmc::detail {

std::vector<TreeEdge> tree_roots(const SemiRegularMesh& mesh) {
  std::vector<TreeEdge> roots;
  for (EdgeRef e : mesh.edges(0)) roots.push_back({e, false});
  return roots;
}

}  // namespace nmc::detail
