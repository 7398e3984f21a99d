// Butterfly and Loop stencils and local frames: see stencil.h for the rules.
#include "wavelet/stencil.h"

#include <cassert>
#include <cmath>
#include <numbers>

namespace nmc {
namespace {

inline int next(int k) { return k == 2 ? 0 : k + 1; }
inline int prev(int k) { return k == 0 ? 2 : k - 1; }

int corner_of(const Triangle& t, std::uint32_t v) { return t[0] == v ? 0 : (t[1] == v ? 1 : 2); }

// The neighbours of corner `corner` of face f in fan order. For a closed fan
// they go around once; for an open (boundary) fan the first and last are the
// two boundary neighbours. Returns whether the fan is closed.
bool ring_neighbors(const SemiRegularMesh& mesh, int level, std::uint32_t f, int corner,
                    std::vector<std::uint32_t>& ring) {
  thread_local std::vector<std::uint32_t> faces;
  bool closed = mesh.faces_around(level, f, corner, faces);
  const std::uint32_t v = mesh.corners(level, f)[corner];
  ring.clear();
  for (std::uint32_t h : faces) {
    const Triangle& t = mesh.corners(level, h);
    ring.push_back(t[next(corner_of(t, v))]);
  }
  if (!closed) {
    const Triangle& t = mesh.corners(level, faces.back());
    ring.push_back(t[prev(corner_of(t, v))]);
  }
  return closed;
}

// The wing corner across edge k of face f, or the parallelogram reflection
// of f's corner opposite that edge when the edge lies on the boundary.
void add_wing(const SemiRegularMesh& mesh, int level, std::uint32_t f, int k, double w, Stencil& out) {
  EdgeRef o = mesh.opposite(level, {f, static_cast<std::uint8_t>(k)});
  const Triangle& t = mesh.corners(level, f);
  if (o.valid()) {
    out.push_back({mesh.corners(level, o.face)[prev(o.k)], w});
  } else {
    assert(mesh.is_boundary_edge(level, f, k) && "restriction invariant: wing face missing");
    out.push_back({t[k], w});
    out.push_back({t[next(k)], w});
    out.push_back({t[prev(k)], -w});
  }
}

// 3/4·v + Σ s_i e_i around the interior vertex at corner `corner` of f,
// e_0 = `other`, scaled by `scale`.
void add_extraordinary(const SemiRegularMesh& mesh, int level, std::uint32_t f, int corner, std::uint32_t other,
                       double scale, Stencil& out) {
  thread_local std::vector<std::uint32_t> ring;
  ring_neighbors(mesh, level, f, corner, ring);
  const int valence = static_cast<int>(ring.size());
  std::size_t start = 0;
  while (start < ring.size() && ring[start] != other) ++start;
  assert(start < ring.size());
  std::vector<double> s = butterfly_extraordinary_weights(valence);
  out.push_back({mesh.corners(level, f)[corner], 0.75 * scale});
  for (int i = 0; i < valence; ++i)
    if (s[static_cast<std::size_t>(i)] != 0.0)
      out.push_back(
          {ring[(start + static_cast<std::size_t>(i)) % ring.size()], s[static_cast<std::size_t>(i)] * scale});
}

// The neighbour of boundary vertex at corner `corner` of f along the
// boundary that is not `other`.
std::uint32_t boundary_neighbor(const SemiRegularMesh& mesh, int level, std::uint32_t f, int corner,
                                std::uint32_t other) {
  thread_local std::vector<std::uint32_t> ring;
  ring_neighbors(mesh, level, f, corner, ring);
  return ring.front() == other ? ring.back() : ring.front();
}

}  // namespace

std::vector<double> butterfly_extraordinary_weights(int valence) {
  if (valence == 3) return {5.0 / 12.0, -1.0 / 12.0, -1.0 / 12.0};
  if (valence == 4) return {3.0 / 8.0, 0.0, -1.0 / 8.0, 0.0};
  std::vector<double> s(static_cast<std::size_t>(valence));
  for (int i = 0; i < valence; ++i) {
    double angle = 2.0 * std::numbers::pi * i / valence;
    s[static_cast<std::size_t>(i)] = (0.25 + std::cos(angle) + 0.5 * std::cos(2.0 * angle)) / valence;
  }
  return s;
}

void butterfly_stencil(const SemiRegularMesh& mesh, int level, EdgeRef e, Stencil& out) {
  out.clear();
  const std::uint32_t f = e.face;
  const int k = e.k;
  const Triangle& t = mesh.corners(level, f);
  const std::uint32_t a = t[k], b = t[next(k)];
  if (mesh.is_boundary_edge(level, f, k)) {
    const std::uint32_t a2 = boundary_neighbor(mesh, level, f, k, b);
    const std::uint32_t b2 = boundary_neighbor(mesh, level, f, next(k), a);
    out.push_back({a2, -1.0 / 16.0});
    out.push_back({a, 9.0 / 16.0});
    out.push_back({b, 9.0 / 16.0});
    out.push_back({b2, -1.0 / 16.0});
    return;
  }
  const EdgeRef o = mesh.opposite(level, e);
  assert(o.valid() && "restriction invariant: face across an interior edge missing");
  const bool extra_a = !mesh.is_boundary_vertex(a) && mesh.valence(a) != 6;
  const bool extra_b = !mesh.is_boundary_vertex(b) && mesh.valence(b) != 6;
  if (extra_a || extra_b) {
    const double scale = (extra_a && extra_b) ? 0.5 : 1.0;
    if (extra_a) add_extraordinary(mesh, level, f, k, b, scale, out);
    if (extra_b) add_extraordinary(mesh, level, f, next(k), a, scale, out);
    return;
  }
  const Triangle& u = mesh.corners(level, o.face);
  out.push_back({a, 0.5});
  out.push_back({b, 0.5});
  out.push_back({t[prev(k)], 0.125});
  out.push_back({u[prev(o.k)], 0.125});
  add_wing(mesh, level, f, next(k), -1.0 / 16.0, out);
  add_wing(mesh, level, f, prev(k), -1.0 / 16.0, out);
  add_wing(mesh, level, o.face, next(o.k), -1.0 / 16.0, out);
  add_wing(mesh, level, o.face, prev(o.k), -1.0 / 16.0, out);
}

double loop_beta(int valence) {
  const double n = valence;
  const double c = 0.375 + 0.25 * std::cos(2.0 * std::numbers::pi / n);
  return (0.625 - c * c) / n;
}

void loop_odd_stencil(const SemiRegularMesh& mesh, int level, EdgeRef e, Stencil& out) {
  out.clear();
  const Triangle& t = mesh.corners(level, e.face);
  const std::uint32_t a = t[e.k], b = t[next(e.k)];
  const EdgeRef o = mesh.opposite(level, e);
  if (!o.valid()) {
    out.push_back({a, 0.5});
    out.push_back({b, 0.5});
    return;
  }
  out.push_back({a, 0.375});
  out.push_back({b, 0.375});
  out.push_back({t[prev(e.k)], 0.125});
  out.push_back({mesh.corners(level, o.face)[prev(o.k)], 0.125});
}

void loop_even_stencil(const SemiRegularMesh& mesh, int level, std::uint32_t f, int corner, Stencil& out) {
  out.clear();
  thread_local std::vector<std::uint32_t> ring;
  const std::uint32_t v = mesh.corners(level, f)[corner];
  const bool closed = ring_neighbors(mesh, level, f, corner, ring);
  if (!closed) {
    out.push_back({v, 0.75});
    out.push_back({ring.front(), 0.125});
    out.push_back({ring.back(), 0.125});
    return;
  }
  const double beta = loop_beta(static_cast<int>(ring.size()));
  out.push_back({v, 1.0 - static_cast<double>(ring.size()) * beta});
  for (std::uint32_t w : ring) out.push_back({w, beta});
}

Vec3d apply_stencil(const Stencil& stencil, std::span<const Vec3d> positions) {
  Vec3d p;
  for (const auto& [v, w] : stencil) p += w * positions[v];
  return p;
}

Vec3d butterfly_predict(const SemiRegularMesh& mesh, int level, EdgeRef e, std::span<const Vec3d> positions,
                        Stencil& scratch) {
  const std::uint32_t f = e.face;
  const int k = e.k;
  const Triangle& t = mesh.corners(level, f);
  const std::uint32_t a = t[k], b = t[next(k)];
  // Fast path: interior edge, both ends regular interior, all four wings present.
  if (!mesh.is_boundary_edge(level, f, k) && mesh.valence(a) == 6 && mesh.valence(b) == 6 &&
      !mesh.is_boundary_vertex(a) && !mesh.is_boundary_vertex(b)) {
    const EdgeRef o = mesh.opposite(level, e);
    const EdgeRef w1 = mesh.opposite(level, {f, static_cast<std::uint8_t>(next(k))});
    const EdgeRef w2 = mesh.opposite(level, {f, static_cast<std::uint8_t>(prev(k))});
    const EdgeRef w3 = mesh.opposite(level, {o.face, static_cast<std::uint8_t>(next(o.k))});
    const EdgeRef w4 = mesh.opposite(level, {o.face, static_cast<std::uint8_t>(prev(o.k))});
    if (w1.valid() && w2.valid() && w3.valid() && w4.valid()) {
      const Triangle& u = mesh.corners(level, o.face);
      auto wing = [&](EdgeRef w) { return positions[mesh.corners(level, w.face)[prev(w.k)]]; };
      return 0.5 * (positions[a] + positions[b]) + 0.125 * (positions[t[prev(k)]] + positions[u[prev(o.k)]]) -
             0.0625 * (wing(w1) + wing(w2) + wing(w3) + wing(w4));
    }
  }
  butterfly_stencil(mesh, level, e, scratch);
  return apply_stencil(scratch, positions);
}

Frame local_frame(const SemiRegularMesh& mesh, int level, EdgeRef e, std::span<const Vec3d> positions) {
  const Triangle& t = mesh.corners(level, e.face);
  const Vec3d pa = positions[t[e.k]], pb = positions[t[next(e.k)]];
  Vec3d n = cross(pb - pa, positions[t[prev(e.k)]] - pa);
  const EdgeRef o = mesh.opposite(level, e);
  if (o.valid()) {
    const Triangle& u = mesh.corners(level, o.face);
    n += cross(pa - pb, positions[u[prev(o.k)]] - pb);
  }
  Vec3d edge = pb - pa;
  double len = norm(n);
  // Deterministic fallbacks: the axis least aligned with the edge (or x).
  auto perpendicular = [](Vec3d d) {
    Vec3d axis = std::abs(d.x) <= std::abs(d.y) && std::abs(d.x) <= std::abs(d.z)
                     ? Vec3d{1, 0, 0}
                     : (std::abs(d.y) <= std::abs(d.z) ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1});
    Vec3d p = cross(d, axis);
    double l = norm(p);
    return l > 0 ? p / l : Vec3d{0, 0, 1};
  };
  // The edge's sign made canonical (first non-zero coordinate positive): the
  // fallback normal must not depend on which way the hierarchy stores the
  // edge, since frame_sign (coding/edge_tree.h) maps a reversed edge's frame
  // (n, t1, t2) to (n, -t1, -t2). (The normals of the two faces cancel
  // exactly, e.g. a fold whose two apexes coincide.)
  const bool flip = edge.x != 0 ? edge.x < 0 : (edge.y != 0 ? edge.y < 0 : edge.z < 0);
  Frame frame;
  frame.n = len > 0 ? n / len : perpendicular(flip ? -1.0 * edge : edge);
  Vec3d t1 = edge - dot(edge, frame.n) * frame.n;
  double l1 = norm(t1);
  frame.t1 = l1 > 0 ? t1 / l1 : perpendicular(frame.n);
  frame.t2 = cross(frame.n, frame.t1);
  return frame;
}

}  // namespace nmc
