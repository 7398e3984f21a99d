// Half-edge collapse simplification with MAPS parameter tracking (see
// simplify.h for the method and the refusal rules).
#include "remesh/simplify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <span>
#include <string>
#include <unordered_map>

#include "mesh/boundary_edges.h"
#include "metric/point_triangle.h"

namespace nmc {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline int next3(int k) { return k == 2 ? 0 : k + 1; }
inline int prev3(int k) { return k == 0 ? 2 : k - 1; }

struct Vec2 {
  double x = 0, y = 0;
};
inline double cross2(Vec2 a, Vec2 b, Vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// Symmetric 4x4 quadric (Garland–Heckbert), upper triangle.
struct Quadric {
  std::array<double, 10> m{};
  void add_plane(Vec3d n, double d, double w) {
    const double p[4] = {n.x, n.y, n.z, d};
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) m[static_cast<std::size_t>(k++)] += w * p[i] * p[j];
  }
  double eval(Vec3d v) const {
    const double p[4] = {v.x, v.y, v.z, 1.0};
    double s = 0;
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) s += (i == j ? 1.0 : 2.0) * m[static_cast<std::size_t>(k++)] * p[i] * p[j];
    return s;
  }
  Quadric& operator+=(const Quadric& o) {
    for (std::size_t i = 0; i < 10; ++i) m[i] += o.m[i];
    return *this;
  }
};

// 4√3·area / Σ edge², 1 for an equilateral triangle, 0 when degenerate.
double quality(Vec3d a, Vec3d b, Vec3d c) {
  const double area2 = norm(cross(b - a, c - a));
  const double s = squared_norm(b - a) + squared_norm(c - b) + squared_norm(a - c);
  return s > 0 ? 2.0 * std::sqrt(3.0) * area2 / s : 0.0;
}

// Conformal flattening (z^a) of the ring around a vertex at `centre`: ring
// vertex i goes to mu[i], its radius raised to the power a and its angle
// (summed over the `faces` corners) scaled by a = 2π/θ_total (π/θ_total when
// the ring is open), scaled so that ring vertex `unit` lies at distance 1.
// False for a degenerate corner or radius.
bool flatten_ring(const std::vector<Vec3d>& positions, Vec3d centre, const std::vector<std::uint32_t>& ring,
                  std::size_t faces, bool closed, std::size_t unit, std::vector<Vec2>& mu) {
  const std::size_t k = ring.size();
  std::vector<double> angle(k, 0.0), radius(k);
  double total = 0;
  for (std::size_t i = 0; i < k; ++i) radius[i] = norm(positions[ring[i]] - centre);
  for (std::size_t i = 0; i < faces; ++i) {
    Vec3d e0 = positions[ring[i]] - centre, e1 = positions[ring[(i + 1) % k]] - centre;
    double a = std::atan2(norm(cross(e0, e1)), dot(e0, e1));
    if (!(a > 1e-12)) return false;  // degenerate corner
    if (i + 1 < k) angle[i + 1] = angle[i] + a;
    total += a;
  }
  for (double r : radius)
    if (!(r > 0)) return false;
  const double power = (closed ? 2.0 * std::numbers::pi : std::numbers::pi) / total;
  mu.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    double r = std::pow(radius[i] / radius[unit], power);
    mu[i] = {r * std::cos(power * angle[i]), r * std::sin(power * angle[i])};
  }
  return true;
}

// A face of a flattened fan: its id and its corners in the chart.
struct FanFace {
  std::uint32_t face;
  Vec2 a, b, c;
};

// The fan face that contains q best (largest smallest barycentric
// coordinate), with q's barycentric coordinates clamped to >= 0 and summing
// to 1. False when q lies outside the fan beyond round-off: the caller then
// refuses its operation, so no clamping can flip a triangle.
bool locate_in_fan(Vec2 q, const std::vector<FanFace>& fan, BaseParam& out) {
  double best = -kInfinity;
  for (const FanFace& g : fan) {
    const double area = cross2(g.a, g.b, g.c);
    std::array<double, 3> w = {cross2(q, g.b, g.c) / area, cross2(g.a, q, g.c) / area, cross2(g.a, g.b, q) / area};
    double worst = std::min({w[0], w[1], w[2]});
    if (worst > best) {
      best = worst;
      out = {g.face, w};
    }
  }
  if (!(best > -1e-12)) return false;
  auto& w = out.bary;
  for (double& x : w) x = std::max(x, 0.0);
  double s = w[0] + w[1] + w[2];
  for (double& x : w) x /= s;
  return true;
}

// Refuse faces of lower quality (4√3·area / Σ edge²). The base triangles'
// shape is the parameterization's: a thin base face stretches its region,
// and the remesh over it is poor. Measured (remesh PSNR, 1.4x budget,
// automatic base size): 0.05 -> 0.2 gives feline 67.8 -> 79.2 dB, bunny
// 73.1 -> 76.5, armadillo-43k 70.7 -> 73.0, venus 81.0 -> 81.9, horse 84.0 ->
// 83.5; 0.12 and 0.27 are worse on feline (73.9, 69.8), 0.35 worse on most.
constexpr double kMinQuality = 0.2;
// Where no collapse meets kMinQuality before the target size (iso-surfaces
// full of slivers: the molecule stops at 2,234 of 20,584 vertices), the
// simplification goes on with this limit: a base that large costs more
// bytes than a low-rate stream holds.
constexpr double kFallbackMinQuality = 0.05;
// The feature planes' weight (SimplifyOptions::feature_angle_deg), per
// squared edge length; the boundary's is 10. Measured on fandisk's remesh
// choice (flipped faces at 60°, the retry's angle): 1 / 10 / 100 / 300 /
// 1,000 / 2,000 / 3,000 / 5,000 / 10,000 give 2 / 1 / 1 / 5 / 0 / 68 / 0 /
// 13 / 22, the base size chosen moving with it (16 to 563 vertices); 3,000
// also gives 0 at 45° (78.40 dB), 1,000 at 30° and 80° 0 and 1.
constexpr double kFeatureWeight = 3000.0;
constexpr double kMinNormalDot = 0.2;  // new face normal vs the one it replaces (cos ~78°)
// Relaxation (relax_vertex()): the feature guard. A base vertex's position
// before relaxation must stay within kRelaxFeatureGap times its ring's mean
// radius of its new star, plus kRelaxCurvature times the distance of the new
// position from the old star (on a curved surface both stars sit below the
// surface by about as much; on a tip or a crease the old position stands far
// above the new star while the new one lies near the old). Measured (remesh
// PSNR, automatic base, two sweeps), gap 0.05 against 0.1 / 0.2 / 0.03 without
// the curvature term: fertility 69.5 / 67.1 / 64.2 / 69.5, fandisk 76.4 /
// 74.6 / 73.0 / 76.3, dinosaur 73.9 / 73.9 / 69.7 / 73.9; the curvature term
// with 1 (2): fertility 69.37 (69.11), fandisk 75.92 (75.84), dinosaur 74.06
// (74.03), rocker-arm 75.74 (75.82), skull 79.46 (79.53), and it lets the
// vertices of coarse bases on curved shapes move at all (icosphere, torus,
// cylinder: the worst tenth of the base triangles 0.54 / 0.37 / 0.39 ->
// 0.62 / 0.43 / 0.51 in quality; without it, unchanged).
constexpr double kRelaxFeatureGap = 0.05;
constexpr double kRelaxCurvature = 1.0;

class Simplifier {
 public:
  Simplifier(const TriangleMesh& in, const SimplifyOptions& options) : in_(in), options_(options) {}

  Status run(BaseDomain& out);

 private:
  struct Ring {
    std::vector<std::uint32_t> faces;     // v's faces, counter-clockwise
    std::vector<std::uint32_t> vertices;  // ring vertices (faces.size(), +1 when open)
    bool closed = false;
  };
  struct Candidate {
    double cost;
    std::uint32_t v, u, version;
    bool operator<(const Candidate& o) const { return cost > o.cost; }  // min-heap
  };

  bool ring_of(std::uint32_t v, Ring& ring) const;
  bool try_collapse(std::uint32_t v, std::uint32_t u, const Ring& ring);
  void push_best(std::uint32_t v);
  void add_edge_plane(std::uint32_t a, std::uint32_t b, Vec3d face_normal, double weight);
  void add_feature_planes(std::span<const EdgeSide> sides);
  void relax();
  bool relax_vertex(std::uint32_t b);
  std::size_t valence(std::uint32_t v) const { return vfaces_[v].size() + (boundary_[v] ? 1 : 0); }

  const TriangleMesh& in_;
  SimplifyOptions options_;
  std::vector<Triangle> faces_;
  std::vector<char> face_alive_;
  std::vector<std::vector<std::uint32_t>> vfaces_;
  std::vector<char> alive_, boundary_;
  std::vector<Quadric> quadric_;
  std::vector<std::vector<std::uint32_t>> face_points_;
  std::vector<BaseParam> params_;
  std::vector<std::uint32_t> version_;
  double min_quality_ = kMinQuality;  // the sliver limit of the current pass (see run())
  std::priority_queue<Candidate> queue_;
  std::size_t collapses_ = 0, relax_moves_ = 0;
  std::vector<Vec3d> origin_;  // relax(): base vertex -> its position before relaxation
};

// The plane through edge (a, b) perpendicular to a face of it (its normal,
// of any length), at both ends: moving either off the plane costs
// weight · distance². The boundary's edges and the feature edges.
void Simplifier::add_edge_plane(std::uint32_t a, std::uint32_t b, Vec3d face_normal, double weight) {
  Vec3d side = cross(in_.positions[b] - in_.positions[a], face_normal);
  const double l = norm(side);
  if (!(l > 0)) return;
  side = side / l;
  quadric_[a].add_plane(side, -dot(side, in_.positions[a]), weight);
  quadric_[b].add_plane(side, -dot(side, in_.positions[a]), weight);
}

// Feature edges (SimplifyOptions::feature_angle_deg): each interior edge
// (two faces; the input is a manifold) whose faces' unit normals are more
// than the angle apart gives both its ends the plane through it
// perpendicular to each face. Faces of zero area have no normal and make no
// feature. Deterministic: the edges in sorted key order.
void Simplifier::add_feature_planes(std::span<const EdgeSide> sides) {
  const double cos_max = std::cos(options_.feature_angle_deg * std::numbers::pi / 180.0);
  auto unit_normal = [&](std::uint32_t f) {
    const Triangle& t = faces_[f];
    const Vec3d n = cross(in_.positions[t[1]] - in_.positions[t[0]], in_.positions[t[2]] - in_.positions[t[0]]);
    const double l = norm(n);
    return l > 0 ? n / l : Vec3d{};
  };
  for (std::size_t i = 0; i + 1 < sides.size(); ++i) {
    if (sides[i].first != sides[i + 1].first) continue;
    const std::uint32_t f = sides[i].second / 3, g = sides[i + 1].second / 3;
    const Vec3d nf = unit_normal(f), ng = unit_normal(g);
    if (nf == Vec3d{} || ng == Vec3d{} || !(dot(nf, ng) < cos_max)) continue;
    const int k = static_cast<int>(sides[i].second % 3);
    const std::uint32_t a = faces_[f][k], b = faces_[f][next3(k)];
    const double w = kFeatureWeight * squared_norm(in_.positions[b] - in_.positions[a]);
    add_edge_plane(a, b, nf, w);
    add_edge_plane(a, b, ng, w);
    ++i;  // the pair's second half
  }
}

bool Simplifier::ring_of(std::uint32_t v, Ring& ring) const {
  ring.faces.clear();
  ring.vertices.clear();
  const auto& incident = vfaces_[v];
  if (incident.empty()) return false;
  // For face (v, x, y) in counter-clockwise order the next face around v is
  // the one whose x is this face's y.
  std::unordered_map<std::uint32_t, std::uint32_t> by_next;
  std::unordered_map<std::uint32_t, int> is_prev;
  for (std::uint32_t f : incident) {
    const Triangle& t = faces_[f];
    int c = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    if (!by_next.emplace(t[next3(c)], f).second) return false;  // non-manifold fan
    ++is_prev[t[prev3(c)]];
  }
  std::uint32_t start = incident[0];
  std::size_t starts = 0;
  for (std::uint32_t f : incident) {
    const Triangle& t = faces_[f];
    int c = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    if (!is_prev.count(t[next3(c)])) {
      start = f;
      ++starts;
    }
  }
  if (starts > 1) return false;
  ring.closed = starts == 0;
  std::uint32_t f = start;
  for (std::size_t i = 0; i < incident.size(); ++i) {
    const Triangle& t = faces_[f];
    int c = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    ring.faces.push_back(f);
    ring.vertices.push_back(t[next3(c)]);
    auto it = by_next.find(t[prev3(c)]);
    if (i + 1 == incident.size()) {
      if (!ring.closed) ring.vertices.push_back(t[prev3(c)]);
      else if (it == by_next.end() || it->second != start) return false;
      break;
    }
    if (it == by_next.end()) return false;
    f = it->second;
  }
  return ring.faces.size() == incident.size();
}

bool Simplifier::try_collapse(std::uint32_t v, std::uint32_t u, const Ring& ring) {
  const std::size_t k = ring.vertices.size();
  std::size_t m = k;
  for (std::size_t i = 0; i < k; ++i)
    if (ring.vertices[i] == u) m = i;
  if (m == k) return false;
  // Boundary rules: a boundary vertex only slides along a boundary edge
  // (u is then an end of the open ring); an interior edge between two
  // boundary vertices would pinch the surface.
  if (boundary_[v]) {
    if (ring.closed || (m != 0 && m != k - 1)) return false;
  } else if (boundary_[u]) {
    // interior v onto a boundary u is fine (the ring of v is closed)
  }
  // Opposite vertices of the edge (v, u): the ring neighbours of u in v's ring.
  std::vector<std::uint32_t> opposite;
  if (ring.closed) {
    opposite = {ring.vertices[(m + 1) % k], ring.vertices[(m + k - 1) % k]};
  } else {
    opposite = {m == 0 ? ring.vertices[1] : ring.vertices[k - 2]};
  }
  // Link condition: the common neighbours of u and v are exactly the opposite vertices.
  Ring ring_u;
  if (!ring_of(u, ring_u)) return false;
  std::size_t common = 0;
  for (std::uint32_t a : ring.vertices)
    if (std::find(ring_u.vertices.begin(), ring_u.vertices.end(), a) != ring_u.vertices.end()) ++common;
  if (common != opposite.size()) return false;
  for (std::uint32_t o : opposite)
    if (valence(o) - 1 < 3) return false;
  if (valence(u) + valence(v) - (ring.closed ? 4 : 3) > static_cast<std::size_t>(options_.max_valence)) return false;
  if (ring.closed && k < 4) return false;  // would leave a doubled triangle

  // Conformal flattening of v's ring (z^a), scale-free: u at distance 1.
  std::vector<Vec2> mu;
  if (!flatten_ring(in_.positions, in_.positions[v], ring.vertices, ring.faces.size(), ring.closed, m, mu))
    return false;
  auto chart = [&](std::uint32_t w) -> Vec2 {
    if (w == v) return {0, 0};
    for (std::size_t i = 0; i < k; ++i)
      if (ring.vertices[i] == w) return mu[i];
    return {kNaN, kNaN};
  };
  // The new faces: v's faces without u, v replaced by u. Check them in the
  // chart (no fold) and in 3D (no flip, no sliver).
  struct NewFace {
    std::uint32_t f;
    Triangle t;
  };
  std::vector<NewFace> new_faces;
  for (std::uint32_t f : ring.faces) {
    Triangle t = faces_[f];
    if (t[0] == u || t[1] == u || t[2] == u) continue;
    Triangle nt = t;
    for (auto& w : nt)
      if (w == v) w = u;
    Vec2 a = chart(nt[0]), b = chart(nt[1]), c = chart(nt[2]);
    if (!(cross2(a, b, c) > 1e-12)) return false;
    const Vec3d &p0 = in_.positions[nt[0]], &p1 = in_.positions[nt[1]], &p2 = in_.positions[nt[2]];
    Vec3d n_new = cross(p1 - p0, p2 - p0);
    Vec3d n_old = cross(in_.positions[t[1]] - in_.positions[t[0]], in_.positions[t[2]] - in_.positions[t[0]]);
    double ln = norm(n_new), lo = norm(n_old);
    if (!(ln > 0) || !(lo > 0) || dot(n_new, n_old) < kMinNormalDot * ln * lo) return false;
    // A face below the limit is refused only if the collapse makes it worse:
    // an input sliver that v's ring already holds (iso-surfaces have many)
    // must not block every collapse through v. Measured: the molecule's base
    // went from 495 vertices (stuck, 234 of its 1,485 edges shorter than
    // 1/100 of the median) to its target 71; remesh 77.83 -> 78.81 dB,
    // non-normal 19.8 -> 9.1 %. dinosaur, fertility, fandisk and rocker-arm
    // are byte-identical; max-planck-5k reaches 36 base vertices instead of
    // 58 (70.25 -> 70.58 dB).
    const double q_new = quality(p0, p1, p2);
    if (q_new < min_quality_ && q_new < quality(in_.positions[t[0]], in_.positions[t[1]], in_.positions[t[2]]))
      return false;
    new_faces.push_back({f, nt});
  }
  // Relocate every parameterized point of the star (and v) into the fan.
  struct Moved {
    std::uint32_t point;
    Vec2 p;
  };
  std::vector<Moved> moved;
  moved.push_back({v, {0, 0}});
  for (std::uint32_t f : ring.faces) {
    const Triangle& t = faces_[f];
    Vec2 c0 = chart(t[0]), c1 = chart(t[1]), c2 = chart(t[2]);
    for (std::uint32_t p : face_points_[f]) {
      const auto& b = params_[p].bary;
      moved.push_back({p, {b[0] * c0.x + b[1] * c1.x + b[2] * c2.x, b[0] * c0.y + b[1] * c1.y + b[2] * c2.y}});
    }
  }
  std::vector<FanFace> fan;
  for (const NewFace& nf_ : new_faces) fan.push_back({nf_.f, chart(nf_.t[0]), chart(nf_.t[1]), chart(nf_.t[2])});
  std::vector<BaseParam> located(moved.size());
  for (std::size_t i = 0; i < moved.size(); ++i)
    if (!locate_in_fan(moved[i].p, fan, located[i])) return false;

  // Commit.
  for (std::uint32_t f : ring.faces) {
    Triangle& t = faces_[f];
    const bool removed = t[0] == u || t[1] == u || t[2] == u;
    face_points_[f].clear();
    if (removed) {
      face_alive_[f] = 0;
      for (std::uint32_t w : t) {
        if (w == v) continue;
        auto& list = vfaces_[w];
        list.erase(std::remove(list.begin(), list.end(), f), list.end());
      }
    } else {
      for (auto& w : t)
        if (w == v) w = u;
      vfaces_[u].push_back(f);
    }
  }
  for (const NewFace& nf_ : new_faces) faces_[nf_.f] = nf_.t;
  vfaces_[v].clear();
  alive_[v] = 0;
  quadric_[u] += quadric_[v];
  for (std::size_t i = 0; i < moved.size(); ++i) {
    params_[moved[i].point] = located[i];
    face_points_[located[i].face].push_back(moved[i].point);
  }
  ++collapses_;
  // Neighbourhoods changed: u, v's ring and u's ring get new candidates.
  std::vector<std::uint32_t> touched = ring.vertices;
  touched.insert(touched.end(), ring_u.vertices.begin(), ring_u.vertices.end());
  for (std::uint32_t w : touched) {
    if (!alive_[w]) continue;
    ++version_[w];
    push_best(w);
  }
  return true;
}

void Simplifier::push_best(std::uint32_t v) {
  Ring ring;
  if (!ring_of(v, ring)) return;
  double best = kInfinity;
  std::uint32_t best_u = 0;
  for (std::size_t i = 0; i < ring.vertices.size(); ++i) {
    std::uint32_t u = ring.vertices[i];
    if (boundary_[v] && (ring.closed || (i != 0 && i + 1 != ring.vertices.size()))) continue;
    Quadric q = quadric_[v];
    q += quadric_[u];
    double cost = q.eval(in_.positions[u]);
    if (cost < best) {
      best = cost;
      best_u = u;
    }
  }
  if (best < kInfinity) queue_.push({std::max(best, 0.0), v, best_u, version_[v]});
}

// Relaxation of the base vertices in the parameter domain, for well-shaped
// base triangles (Guskov, Vidimče, Sweldens, Schröder, "Normal Meshes"
// (2000): the base vertices are relaxed over the surface through the
// parameterization). An interior base vertex b moves, inside its star
// flattened conformally as for a collapse, towards the centroid of its ring's
// images: to the input vertex of the star whose image is nearest to that
// point (or to halfway there). The base vertex then still is an input vertex
// at a corner of its faces, as the remesher's charts assume (a base vertex is
// representable in every chart of its faces). The star keeps its faces; b's
// old input vertex and the points parameterized in the star are relocated
// into the new fan (bijective as in a collapse). A move is kept only if the
// star's worst face quality in 3D rises, no face turns by more than a
// collapse may, and every point stays inside the fan.
bool Simplifier::relax_vertex(std::uint32_t b) {
  Ring ring;
  if (!ring_of(b, ring) || !ring.closed) return false;
  const std::size_t k = ring.vertices.size();
  const Vec3d pb = in_.positions[b];
  std::vector<Vec2> mu;
  if (!flatten_ring(in_.positions, pb, ring.vertices, k, true, 0, mu)) return false;
  Vec2 centroid;
  double mean_radius = 0;
  for (std::size_t i = 0; i < k; ++i) {
    centroid.x += mu[i].x / static_cast<double>(k);
    centroid.y += mu[i].y / static_cast<double>(k);
    mean_radius += norm(in_.positions[ring.vertices[i]] - pb) / static_cast<double>(k);
  }
  // b's corner at `centre`, the ring at mu.
  auto chart = [&](std::uint32_t w, Vec2 centre) -> Vec2 {
    if (w == b) return centre;
    for (std::size_t i = 0; i < k; ++i)
      if (ring.vertices[i] == w) return mu[i];
    return {kNaN, kNaN};
  };
  // Corner j of face t in 3D with b at `centre`.
  auto corner = [&](const Triangle& t, int j, Vec3d centre) {
    return t[static_cast<std::size_t>(j)] == b ? centre : in_.positions[t[static_cast<std::size_t>(j)]];
  };
  // The star's points in the current chart: b's own input vertex at the
  // origin and the points parameterized in its faces.
  std::vector<std::uint32_t> points{b};
  std::vector<Vec2> uv{{0, 0}};
  for (std::uint32_t f : ring.faces) {
    const Triangle& t = faces_[f];
    const Vec2 c0 = chart(t[0], {0, 0}), c1 = chart(t[1], {0, 0}), c2 = chart(t[2], {0, 0});
    for (std::uint32_t p : face_points_[f]) {
      const auto& w = params_[p].bary;
      points.push_back(p);
      uv.push_back({w[0] * c0.x + w[1] * c1.x + w[2] * c2.x, w[0] * c0.y + w[1] * c1.y + w[2] * c2.y});
    }
  }
  // Worst 3D quality of the star with b at position centre; -1 if a face
  // turns by more than a collapse may.
  std::vector<Vec3d> old_normals;
  for (std::uint32_t f : ring.faces) {
    const Triangle& t = faces_[f];
    old_normals.push_back(cross(in_.positions[t[1]] - in_.positions[t[0]], in_.positions[t[2]] - in_.positions[t[0]]));
  }
  auto star_quality = [&](Vec3d centre) {
    double worst = kInfinity;
    for (std::size_t i = 0; i < ring.faces.size(); ++i) {
      const Triangle& t = faces_[ring.faces[i]];
      const Vec3d p0 = corner(t, 0, centre), p1 = corner(t, 1, centre), p2 = corner(t, 2, centre);
      worst = std::min(worst, quality(p0, p1, p2));
      const Vec3d n = cross(p1 - p0, p2 - p0);
      if (!(dot(n, old_normals[i]) >= kMinNormalDot * norm(n) * norm(old_normals[i]))) return -1.0;
    }
    return worst;
  };
  const double old_quality = star_quality(pb);
  std::size_t tried = 0;  // the candidate of the previous step (0: b itself)
  std::vector<FanFace> fan;
  for (double step : {1.0, 0.5}) {
    const Vec2 goal = {step * centroid.x, step * centroid.y};
    std::size_t pick = 0;
    double nearest = kInfinity;
    for (std::size_t i = 1; i < points.size(); ++i) {
      if (boundary_[points[i]]) continue;
      const double d = (uv[i].x - goal.x) * (uv[i].x - goal.x) + (uv[i].y - goal.y) * (uv[i].y - goal.y);
      if (d < nearest) {
        nearest = d;
        pick = i;
      }
    }
    if (pick == 0 || pick == tried) continue;
    tried = pick;
    const Vec2 c = uv[pick];
    const std::uint32_t p = points[pick];
    fan.clear();
    bool fan_ok = true;
    for (std::uint32_t f : ring.faces) {
      const Triangle& t = faces_[f];
      fan.push_back({f, chart(t[0], c), chart(t[1], c), chart(t[2], c)});
      if (!(cross2(fan.back().a, fan.back().b, fan.back().c) > 1e-12)) fan_ok = false;
    }
    if (!fan_ok) continue;
    if (!(star_quality(in_.positions[p]) > old_quality + 1e-9)) continue;
    // Features stay: the old position must lie near the new star (a base
    // vertex on a tip or a crease moved off it cuts the feature off the base,
    // and piercing from the flat faces left misses it: measured on the
    // dinosaur, one valence-3 tip moved by 0.6 of its ring's radius took the
    // remesh from 73.6 to 63.1 dB).
    double gap = kInfinity, old_gap = kInfinity;
    for (std::uint32_t f : ring.faces) {
      const Triangle& t = faces_[f];
      const Vec3d np = in_.positions[p], op = origin_[b];
      gap = std::min(gap,
                     detail::point_triangle_squared_distance(op, corner(t, 0, np), corner(t, 1, np), corner(t, 2, np)));
      old_gap = std::min(
          old_gap, detail::point_triangle_squared_distance(np, corner(t, 0, op), corner(t, 1, op), corner(t, 2, op)));
    }
    if (!(std::sqrt(gap) <= kRelaxFeatureGap * mean_radius + kRelaxCurvature * std::sqrt(old_gap))) continue;
    // Relocate every point but p (the new corner) into the new fan.
    std::vector<BaseParam> located(points.size());
    bool inside = true;
    for (std::size_t i = 0; i < points.size() && inside; ++i)
      if (i != pick) inside = locate_in_fan(uv[i], fan, located[i]);
    if (!inside) continue;
    // Commit: p takes b's place in the star's faces; b becomes a point.
    for (std::uint32_t f : ring.faces) {
      face_points_[f].clear();
      for (auto& w : faces_[f])
        if (w == b) w = p;
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i == pick) continue;
      params_[points[i]] = located[i];
      face_points_[located[i].face].push_back(points[i]);
    }
    origin_[p] = origin_[b];
    vfaces_[p] = std::move(vfaces_[b]);
    vfaces_[b].clear();
    alive_[p] = 1;
    alive_[b] = 0;
    return true;
  }
  return false;
}

void Simplifier::relax() {
  const std::size_t nv = in_.positions.size();
  origin_ = in_.positions;
  std::vector<std::uint32_t> base;
  for (int sweep = 0; sweep < options_.relax_sweeps; ++sweep) {
    base.clear();
    for (std::uint32_t b = 0; b < nv; ++b)
      if (alive_[b] && !boundary_[b]) base.push_back(b);
    std::size_t moves = 0;
    for (std::uint32_t b : base)
      if (relax_vertex(b)) ++moves;
    relax_moves_ += moves;
    if (moves == 0) break;
  }
}

Status Simplifier::run(BaseDomain& out) {
  const std::size_t nv = in_.positions.size(), nf = in_.triangles.size();
  faces_ = in_.triangles;
  face_alive_.assign(nf, 1);
  vfaces_.assign(nv, {});
  alive_.assign(nv, 1);
  boundary_.assign(nv, 0);
  quadric_.assign(nv, {});
  face_points_.assign(nf, {});
  params_.assign(nv, {});
  version_.assign(nv, 0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Triangle& t = faces_[f];
    for (int c = 0; c < 3; ++c) {
      vfaces_[t[c]].push_back(f);
    }
    Vec3d n = cross(in_.positions[t[1]] - in_.positions[t[0]], in_.positions[t[2]] - in_.positions[t[0]]);
    double area2 = norm(n);
    if (area2 > 0) {
      n = n / area2;
      for (std::uint32_t w : t) quadric_[w].add_plane(n, -dot(n, in_.positions[t[0]]), 0.5 * area2);
    }
  }
  // Boundary edges: a plane through the edge, perpendicular to its face,
  // heavily weighted, keeps the boundary in place.
  const std::vector<EdgeSide> sides = sorted_edge_sides(faces_);
  const std::vector<std::uint8_t> boundary_edges = boundary_edge_mask(sides, nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Triangle& t = faces_[f];
    for (int c = 0; c < 3; ++c) {
      if (!((boundary_edges[f] >> c) & 1u)) continue;
      boundary_[t[c]] = boundary_[t[next3(c)]] = 1;
      const Vec3d n = cross(in_.positions[t[1]] - in_.positions[t[0]], in_.positions[t[2]] - in_.positions[t[0]]);
      add_edge_plane(t[c], t[next3(c)], n, 10.0 * squared_norm(in_.positions[t[next3(c)]] - in_.positions[t[c]]));
    }
  }
  if (options_.feature_angle_deg > 0) add_feature_planes(sides);
  std::size_t target = options_.target_vertices;
  if (target == 0)
    target = std::max<std::size_t>(4, static_cast<std::size_t>(0.5 * std::sqrt(static_cast<double>(nv))));
  for (std::uint32_t v = 0; v < nv; ++v) push_best(v);
  std::size_t alive_count = nv;
  Ring ring;
  for (double min_quality : {kMinQuality, kFallbackMinQuality}) {
    if (min_quality != min_quality_) {
      // Second pass: every vertex left is stuck under the first limit;
      // queue them all again.
      min_quality_ = min_quality;
      for (std::uint32_t v = 0; v < nv; ++v)
        if (alive_[v]) {
          ++version_[v];
          push_best(v);
        }
    }
    while (alive_count > target && !queue_.empty()) {
      Candidate c = queue_.top();
      queue_.pop();
      if (!alive_[c.v] || c.version != version_[c.v]) continue;
      if (!ring_of(c.v, ring)) continue;
      bool done = alive_[c.u] && try_collapse(c.v, c.u, ring);
      if (!done) {
        // Try the other neighbours, cheapest first.
        std::vector<std::pair<double, std::uint32_t>> others;
        for (std::uint32_t u : ring.vertices) {
          if (u == c.u) continue;
          Quadric q = quadric_[c.v];
          q += quadric_[u];
          others.push_back({q.eval(in_.positions[u]), u});
        }
        std::sort(others.begin(), others.end());
        for (const auto& [cost, u] : others)
          if (try_collapse(c.v, u, ring)) {
            done = true;
            break;
          }
      }
      if (done) --alive_count;
      // else: v is stuck until its neighbourhood changes (its version moves).
    }
    if (alive_count <= target) break;
  }
  relax();

  // Compact the base mesh; parameters of the base vertices are corners.
  std::vector<std::uint32_t> vertex_index(nv, 0xffffffffu), face_index(nf, 0xffffffffu);
  for (std::uint32_t v = 0; v < nv; ++v)
    if (alive_[v]) {
      vertex_index[v] = static_cast<std::uint32_t>(out.base.positions.size());
      out.base.positions.push_back(in_.positions[v]);
      out.base_to_input.push_back(v);
    }
  for (std::uint32_t f = 0; f < nf; ++f)
    if (face_alive_[f]) {
      face_index[f] = static_cast<std::uint32_t>(out.base.triangles.size());
      const Triangle& t = faces_[f];
      out.base.triangles.push_back({vertex_index[t[0]], vertex_index[t[1]], vertex_index[t[2]]});
    }
  out.params.resize(nv);
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (alive_[v]) {
      std::uint32_t f = vfaces_[v].front();
      const Triangle& t = faces_[f];
      BaseParam p;
      p.face = face_index[f];
      p.bary = {t[0] == v ? 1.0 : 0.0, t[1] == v ? 1.0 : 0.0, t[2] == v ? 1.0 : 0.0};
      out.params[v] = p;
    } else {
      out.params[v] = {face_index[params_[v].face], params_[v].bary};
      if (out.params[v].face == 0xffffffffu) return internal_error("simplify: a point lost its face");
    }
  }
  out.collapses = collapses_;
  out.relax_moves = relax_moves_;
  return ok_status();
}

}  // namespace

Result<BaseDomain> simplify_to_base(const TriangleMesh& input, const SimplifyOptions& options) {
  if (input.triangles.empty()) return invalid_mesh("simplify: the mesh has no face");
  BaseDomain out;
  Simplifier simplifier(input, options);
  NMC_RETURN_IF_ERROR(simplifier.run(out));
  return out;
}

}  // namespace nmc
