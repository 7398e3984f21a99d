// Base-mesh connectivity encoder.
//
// This work is based on: Rossignac, "Edgebreaker" (1999); Touma, Gotsman,
// "Triangle Mesh Compression" (1998). See connectivity_shared.h.
#include "coding/connectivity_encoder.h"

#include <string>
#include <unordered_map>

#include "coding/arith_encoder.h"
#include "coding/connectivity_shared.h"
#include "mesh/edge_key.h"

namespace nmc::detail {
namespace {
constexpr std::uint32_t kNone = 0xffffffffu;
}  // namespace

Result<EncodedConnectivity> encode_connectivity(const TriangleMesh& base) {
  const auto nv = static_cast<std::uint32_t>(base.positions.size());
  if (base.positions.size() > kMaxBaseVertices || base.triangles.size() > kMaxBaseFaces)
    return resource_limit("base mesh too large for the connectivity coder");
  // Close every boundary loop with a dummy vertex.
  std::vector<Triangle> faces = base.triangles;
  std::unordered_map<std::uint64_t, std::uint32_t> face_of;  // directed half-edge -> face
  face_of.reserve(faces.size() * 4);
  for (std::uint32_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) face_of[directed_edge_key(faces[f][k], faces[f][(k + 1) % 3])] = f;
  std::vector<std::uint32_t> boundary_next(nv, kNone);  // boundary half-edge x->y: next[x] = y
  for (const Triangle& t : base.triangles)
    for (int k = 0; k < 3; ++k)
      if (!face_of.count(directed_edge_key(t[(k + 1) % 3], t[k]))) boundary_next[t[k]] = t[(k + 1) % 3];
  std::uint32_t total_vertices = nv;
  std::vector<bool> is_dummy(nv, false);
  for (std::uint32_t start = 0; start < nv; ++start) {
    if (boundary_next[start] == kNone) continue;
    const std::uint32_t d = total_vertices++;
    is_dummy.push_back(true);
    std::uint32_t x = start;
    do {
      const std::uint32_t y = boundary_next[x];
      boundary_next[x] = kNone;
      faces.push_back({y, x, d});
      x = y;
    } while (x != start && boundary_next[x] != kNone);
  }
  for (std::uint32_t f = static_cast<std::uint32_t>(base.triangles.size()); f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) face_of[directed_edge_key(faces[f][k], faces[f][(k + 1) % 3])] = f;

  ArithEncoder coder;
  BitModel more_model, dummy_model;
  BitModel is_c[kConnectivityContexts], is_l[kConnectivityContexts], is_r[kConnectivityContexts];
  std::vector<std::uint32_t> dec(total_vertices, kNone), own;  // own: decoded -> closed-mesh vertex
  std::vector<bool> decoded_face(faces.size(), false);
  std::vector<Triangle> decoded_faces;  // decoded ids, decoding order
  ActiveBoundary boundary(total_vertices);
  std::vector<std::uint32_t> stack, gap_list;
  auto assign = [&](std::uint32_t v) {
    dec[v] = static_cast<std::uint32_t>(own.size());
    own.push_back(v);
    coder.encode(dummy_model, is_dummy[v] ? 1 : 0);
    return dec[v];
  };
  int prev_symbol = kSymC;
  std::uint32_t next_seed = 0;
  while (true) {
    while (next_seed < faces.size() && decoded_face[next_seed]) ++next_seed;
    if (next_seed == faces.size()) break;
    coder.encode(more_model, 1);
    const Triangle& s = faces[next_seed];
    decoded_face[next_seed] = true;
    const std::uint32_t a = assign(s[0]), b = assign(s[1]), c = assign(s[2]);
    decoded_faces.push_back({a, b, c});
    const std::uint32_t h = boundary.add_seed(a, b, c);
    stack.insert(stack.end(), {h, h + 1, h + 2});
    while (!stack.empty()) {
      const std::uint32_t g = stack.back();
      stack.pop_back();
      if (!boundary.alive(g)) continue;
      const std::uint32_t da = boundary.at(g).from, db = boundary.at(g).to;
      const std::uint32_t oa = own[da], ob = own[db];
      auto it = face_of.find(directed_edge_key(ob, oa));
      if (it == face_of.end()) return internal_error("connectivity: open edge in the closed mesh");
      const std::uint32_t f = it->second;
      const Triangle& t = faces[f];
      const int kb = t[0] == ob ? 0 : (t[1] == ob ? 1 : 2);
      const std::uint32_t oc = t[(kb + 2) % 3];
      int symbol;
      std::uint32_t dc;
      const bool is_new = dec[oc] == kNone;
      if (is_new) {
        symbol = kSymC;
      } else if (dec[oc] == boundary.at(boundary.at(g).prev).from) {
        symbol = kSymL;
      } else if (dec[oc] == boundary.at(boundary.at(g).next).to) {
        symbol = kSymR;
      } else {
        symbol = kSymS;
      }
      coder.encode(is_c[prev_symbol], symbol == kSymC);
      if (symbol != kSymC) {
        coder.encode(is_l[prev_symbol], symbol == kSymL);
        if (symbol != kSymL) coder.encode(is_r[prev_symbol], symbol == kSymR);
      }
      if (is_new) {
        dc = assign(oc);
      } else {
        dc = dec[oc];
        if (symbol == kSymS) coder.encode_bits(dc, bits_for(own.size()));
      }
      prev_symbol = symbol;
      const ActiveBoundary::Attach at = boundary.attach(g, dc, is_new);
      if (at.needs_glue) {
        // The gap F fills: rotate clockwise around c from F to the first
        // decoded face Y; its outgoing half-edge c->a' is where a->c continues.
        std::uint32_t from = oa, o = kNone;
        for (std::size_t guard = 0; guard <= faces.size(); ++guard) {
          auto y = face_of.find(directed_edge_key(oc, from));
          if (y == face_of.end()) return internal_error("connectivity: open fan");
          if (decoded_face[y->second]) {
            o = boundary.find(dc, dec[from]);
            break;
          }
          const Triangle& yt = faces[y->second];
          const int kc = yt[0] == oc ? 0 : (yt[1] == oc ? 1 : 2);
          from = yt[(kc + 2) % 3];
        }
        if (o == kNone) return internal_error("connectivity: no gap found");
        boundary.gaps(dc, at.h2, gap_list);
        std::uint32_t index = 0;
        while (index < gap_list.size() && gap_list[index] != o) ++index;
        if (index == gap_list.size()) return internal_error("connectivity: gap not on the boundary");
        coder.encode_bits(index, bits_for(gap_list.size()));
        boundary.glue(at, o);
      }
      decoded_face[f] = true;
      decoded_faces.push_back({db, da, dc});
      stack.push_back(at.h1);
      stack.push_back(at.h2);
    }
  }
  coder.encode(more_model, 0);

  EncodedConnectivity out;
  out.bytes = coder.finish();
  std::vector<std::uint32_t> real_id(own.size(), kNone);
  std::uint32_t next_real = 0;
  for (std::uint32_t d = 0; d < own.size(); ++d)
    if (!is_dummy[own[d]]) real_id[d] = next_real++;
  out.decoded.positions.resize(nv);
  for (const Triangle& t : decoded_faces) {
    if (real_id[t[0]] == kNone || real_id[t[1]] == kNone || real_id[t[2]] == kNone) continue;
    out.decoded.triangles.push_back({real_id[t[0]], real_id[t[1]], real_id[t[2]]});
  }
  out.to_decoded.assign(nv, kNone);
  for (std::uint32_t d = 0; d < own.size(); ++d)
    if (real_id[d] != kNone) out.to_decoded[own[d]] = real_id[d];
  for (std::uint32_t v = 0; v < nv; ++v)
    if (out.to_decoded[v] == kNone) return invalid_mesh("connectivity: vertex " + std::to_string(v) + " unused");
  return out;
}

}  // namespace nmc::detail
