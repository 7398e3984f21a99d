// Base-mesh connectivity decoder.
//
// This work is based on: Rossignac, "Edgebreaker" (1999); Touma, Gotsman,
// "Triangle Mesh Compression" (1998). See connectivity_shared.h.
#include "coding/connectivity_decoder.h"

#include <algorithm>
#include <string>
#include <unordered_set>

#include "coding/arith_decoder.h"
#include "coding/connectivity_shared.h"
#include "mesh/edge_key.h"

namespace nmc::detail {
namespace {
Status corrupt(const std::string& m) { return {StatusCode::CorruptStream, "base connectivity: " + m}; }
}  // namespace

Result<TriangleMesh> decode_connectivity(std::span<const std::uint8_t> bytes, std::uint32_t vertices,
                                         std::uint32_t faces) {
  if (vertices > kMaxBaseVertices || faces > kMaxBaseFaces || vertices < 3 || faces == 0)
    return corrupt("base counts out of range");
  // Closed-mesh totals: a dummy face per boundary edge (<= 3 per face), a
  // dummy vertex per boundary loop (<= 1 per face).
  const std::uint64_t max_faces = 4ull * faces + 4, max_vertices = std::uint64_t{vertices} + faces + 3;
  ArithDecoder coder(bytes, /*complete=*/true);  // the section is whole (the container checks)
  BitModel more_model, dummy_model;
  BitModel is_c[kConnectivityContexts], is_l[kConnectivityContexts], is_r[kConnectivityContexts];
  std::vector<bool> is_dummy;
  std::vector<Triangle> decoded;
  std::unordered_set<std::uint64_t> used;  // directed half-edges of decoded faces
  ActiveBoundary boundary(vertices);
  std::vector<std::uint32_t> stack, gap_list;
  // Where a corrupt section fails: the face being decoded and the section
  // byte the coder has read up to.
  auto where = [&](const std::string& m) {
    const std::uint64_t byte = std::min<std::uint64_t>(coder.position(), bytes.size());
    return corrupt("face " + std::to_string(decoded.size()) + ", byte " + std::to_string(byte) +
                   " of the section: " + m);
  };
  auto fresh = [&]() -> Result<std::uint32_t> {
    if (is_dummy.size() >= max_vertices) return where("more vertices than declared");
    is_dummy.push_back(coder.decode(dummy_model) != 0);
    return static_cast<std::uint32_t>(is_dummy.size() - 1);
  };
  auto add_face = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) -> Status {
    if (decoded.size() >= max_faces) return where("more faces than declared");
    if (a == b || b == c || c == a) return where("a face repeats a vertex");
    for (std::uint64_t k : {directed_edge_key(a, b), directed_edge_key(b, c), directed_edge_key(c, a)})
      if (!used.insert(k).second) return where("an edge is used twice in one direction");
    decoded.push_back({a, b, c});
    return ok_status();
  };
  int prev_symbol = kSymC;
  while (coder.decode(more_model) == 1) {
    NMC_ASSIGN_OR_RETURN(std::uint32_t a, fresh());
    NMC_ASSIGN_OR_RETURN(std::uint32_t b, fresh());
    NMC_ASSIGN_OR_RETURN(std::uint32_t c, fresh());
    NMC_RETURN_IF_ERROR(add_face(a, b, c));
    const std::uint32_t h = boundary.add_seed(a, b, c);
    stack.insert(stack.end(), {h, h + 1, h + 2});
    while (!stack.empty()) {
      const std::uint32_t g = stack.back();
      stack.pop_back();
      if (!boundary.alive(g)) continue;
      const std::uint32_t da = boundary.at(g).from, db = boundary.at(g).to;
      int symbol = kSymC;
      if (coder.decode(is_c[prev_symbol]) == 0) {
        symbol = kSymL;
        if (coder.decode(is_l[prev_symbol]) == 0) symbol = coder.decode(is_r[prev_symbol]) ? kSymR : kSymS;
      }
      prev_symbol = symbol;
      std::uint32_t dc;
      const bool is_new = symbol == kSymC;
      if (is_new) {
        NMC_ASSIGN_OR_RETURN(dc, fresh());
      } else if (symbol == kSymL) {
        dc = boundary.at(boundary.at(g).prev).from;
      } else if (symbol == kSymR) {
        dc = boundary.at(boundary.at(g).next).to;
      } else {
        dc = coder.decode_bits(bits_for(is_dummy.size()));
        if (dc >= is_dummy.size()) return where("vertex reference out of range");
      }
      NMC_RETURN_IF_ERROR(add_face(db, da, dc));
      const ActiveBoundary::Attach at = boundary.attach(g, dc, is_new);
      if (at.needs_glue) {
        boundary.gaps(dc, at.h2, gap_list);
        if (gap_list.empty()) return where("no boundary gap at a vertex reference");
        const std::uint32_t index = coder.decode_bits(bits_for(gap_list.size()));
        if (index >= gap_list.size()) return where("gap index out of range");
        boundary.glue(at, gap_list[index]);
      }
      stack.push_back(at.h1);
      stack.push_back(at.h2);
    }
  }
  std::vector<std::uint32_t> real_id(is_dummy.size(), 0xffffffffu);
  std::uint32_t next_real = 0;
  for (std::size_t d = 0; d < is_dummy.size(); ++d)
    if (!is_dummy[d]) real_id[d] = next_real++;
  if (next_real != vertices)
    return corrupt("decoded " + std::to_string(next_real) + " vertices, declared " + std::to_string(vertices));
  TriangleMesh mesh;
  mesh.positions.resize(vertices);
  for (const Triangle& t : decoded) {
    if (is_dummy[t[0]] || is_dummy[t[1]] || is_dummy[t[2]]) continue;
    mesh.triangles.push_back({real_id[t[0]], real_id[t[1]], real_id[t[2]]});
  }
  if (mesh.triangles.size() != faces)
    return corrupt("decoded " + std::to_string(mesh.triangles.size()) + " faces, declared " + std::to_string(faces));
  return mesh;
}

}  // namespace nmc::detail
