// See patch_flatten.h.
#include "remesh/patch_flatten.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "mesh/boundary_edges.h"
#include "mesh/edge_key.h"

namespace nmc {
namespace {

// Barycentric coordinates of p (projected on the triangle's plane) in abc,
// clamped to the triangle; nullopt if abc has no area.
std::optional<std::array<double, 3>> barycentric(Vec3d a, Vec3d b, Vec3d c, Vec3d p) {
  const Vec3d n = cross(b - a, c - a);
  const double n2 = dot(n, n);
  if (!(n2 > 0)) return std::nullopt;
  std::array<double, 3> w = {dot(n, cross(c - b, p - b)) / n2, dot(n, cross(a - c, p - c)) / n2, 0.0};
  w[2] = 1.0 - w[0] - w[1];
  double sum = 0;
  for (double& x : w) sum += (x = std::clamp(x, 0.0, 1.0));
  for (double& x : w) x /= sum;
  return w;
}

// True if the plane points of a disk patch, in a map about isometric in
// scale (conformal_map pins two vertices at their 3D distance), are one to
// one: every triangle counter-clockwise with at least kMinPlaneArea of its
// 3D area, and the boundary loop not crossing itself. (A triangulated disk
// whose triangles all keep their orientation and whose boundary is a simple
// curve is embedded.)
// Every argument is in the patch's local vertex indices: `positions` its
// vertices' 3D points, `triangles` its triangles, `loop` its boundary.
bool one_to_one(std::span<const Vec3d> positions, std::span<const Triangle> triangles,
                std::span<const std::uint32_t> loop, const std::vector<PlanePoint>& plane) {
  constexpr double kMinPlaneArea = 0.05;
  for (const Triangle& u : triangles) {
    const double area3 = norm(cross(positions[u[1]] - positions[u[0]], positions[u[2]] - positions[u[0]]));
    if (!(orient2(plane[u[0]], plane[u[1]], plane[u[2]]) > kMinPlaneArea * area3)) return false;
  }
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the wrap
      const PlanePoint a = plane[loop[i]], b = plane[loop[(i + 1) % n]];
      const PlanePoint c = plane[loop[j]], d = plane[loop[(j + 1) % n]];
      const double o1 = orient2(a, b, c), o2 = orient2(a, b, d), o3 = orient2(c, d, a), o4 = orient2(c, d, b);
      if (((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0))) return false;
    }
  return true;
}

// Least squares conformal map of a disk patch (Lévy, Petitjean, Ray,
// Maillot, "Least squares conformal maps for automatic texture atlas
// generation", 2002): per triangle, in its own plane's complex coordinate z,
// the map U is conformal where sum_j (z_{j+2} - z_{j+1}) U_j = 0 (the
// Cauchy-Riemann condition of the linear interpolant, up to the factor
// i / (4 A)); the squared residuals, each over the triangle's area, are
// minimized with two boundary vertices pinned. A developable patch (a plane
// meeting a wall at a crease) comes out isometric up to scale (the pins sit
// at their 3D distance, a chord of the unfolded patch), where the mean value
// map onto a circle squeezed the wall (fandisk's regions). nullopt if the
// solve fails. Arguments as for one_to_one().
std::optional<std::vector<PlanePoint>> conformal_map(std::span<const Vec3d> positions,
                                                     std::span<const Triangle> triangles,
                                                     std::span<const std::uint32_t> loop) {
  const std::size_t n = positions.size();
  if (n < 3 || loop.size() < 2) return std::nullopt;
  // Pinned: the first loop vertex and the loop vertex farthest from it.
  const std::uint32_t pin0 = loop[0];
  std::uint32_t pin1 = loop[1];
  double far = -1;
  for (std::uint32_t v : loop)
    if (const double d = norm(positions[v] - positions[pin0]); d > far) {
      far = d;
      pin1 = v;
    }
  if (!(far > 0)) return std::nullopt;
  std::vector<std::uint32_t> unknown(n, kNoIndex);
  std::uint32_t m = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    if (i != pin0 && i != pin1) unknown[i] = m++;
  const PlanePoint pinned0{0, 0}, pinned1{far, 0};
  // Unknowns: u of free vertex k at 2k, v at 2k + 1.
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> rhs;
  std::size_t row = 0;
  for (const Triangle& tri : triangles) {
    const Vec3d a = positions[tri[0]], b = positions[tri[1]], c = positions[tri[2]];
    const Vec3d normal = cross(b - a, c - a);
    const double twice_area = norm(normal);
    const double ab = norm(b - a);
    if (!(twice_area > 0) || !(ab > 0)) continue;
    const Vec3d ex = (b - a) / ab, ey = cross(normal / twice_area, ex);
    const PlanePoint z[3] = {{0, 0}, {ab, 0}, {dot(c - a, ex), dot(c - a, ey)}};
    const double w = 1.0 / std::sqrt(0.5 * twice_area);
    double re_rhs = 0, im_rhs = 0;
    for (int j = 0; j < 3; ++j) {
      // e_j = z_{j+2} - z_{j+1} = ea + i eb; e_j U_j = (ea u - eb v) + i (ea v + eb u).
      const PlanePoint p = z[(j + 2) % 3], q = z[(j + 1) % 3];
      const double ea = w * (p.u - q.u), eb = w * (p.v - q.v);
      const std::uint32_t i = tri[static_cast<std::size_t>(j)];
      if (unknown[i] == kNoIndex) {
        const PlanePoint fixed = i == pin0 ? pinned0 : pinned1;
        re_rhs -= ea * fixed.u - eb * fixed.v;
        im_rhs -= ea * fixed.v + eb * fixed.u;
        continue;
      }
      const auto k = static_cast<Eigen::Index>(2 * unknown[i]);
      entries.emplace_back(static_cast<Eigen::Index>(row), k, ea);
      entries.emplace_back(static_cast<Eigen::Index>(row), k + 1, -eb);
      entries.emplace_back(static_cast<Eigen::Index>(row + 1), k, eb);
      entries.emplace_back(static_cast<Eigen::Index>(row + 1), k + 1, ea);
    }
    rhs.push_back(re_rhs);
    rhs.push_back(im_rhs);
    row += 2;
  }
  if (m == 0) return std::nullopt;
  Eigen::SparseMatrix<double> system(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(2 * m));
  system.setFromTriplets(entries.begin(), entries.end());
  const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
  const Eigen::SparseMatrix<double> normal_matrix = system.transpose() * system;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal_matrix);
  if (solver.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd x = solver.solve(system.transpose() * b);
  if (solver.info() != Eigen::Success) return std::nullopt;
  std::vector<PlanePoint> plane(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i == pin0) plane[i] = pinned0;
    else if (i == pin1) plane[i] = pinned1;
    else plane[i] = {x(2 * unknown[i]), x(2 * unknown[i] + 1)};
    if (!std::isfinite(plane[i].u) || !std::isfinite(plane[i].v)) return std::nullopt;
  }
  return plane;
}

}  // namespace

std::vector<std::array<std::uint32_t, 3>> triangle_neighbours(const TriangleMesh& mesh) {
  std::vector<std::array<std::uint32_t, 3>> across(mesh.triangles.size(), {kNoIndex, kNoIndex, kNoIndex});
  // Each undirected edge: its first (triangle, corner), its second
  // triangle, and how many faces it has.
  struct Seen {
    std::uint32_t t, k, second_t, second_k, count;
  };
  std::unordered_map<std::uint64_t, Seen> edges;
  edges.reserve(mesh.triangles.size() * 2);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t k = 0; k < 3; ++k) {
      const Triangle& tri = mesh.triangles[t];
      auto [it, inserted] =
          edges.try_emplace(undirected_edge_key(tri[k], tri[(k + 1) % 3]), Seen{t, k, kNoIndex, 0, 1});
      if (inserted) continue;
      if (++it->second.count == 2) {
        it->second.second_t = t;
        it->second.second_k = k;
      }
    }
  for (const auto& [key, e] : edges)
    if (e.count == 2) {
      across[e.t][e.k] = e.second_t;
      across[e.second_t][e.second_k] = e.t;
    }
  return across;
}

PlanePoint InputPatch::plane_of(std::uint32_t input_vertex) const {
  const auto it = std::lower_bound(vertices_.begin(), vertices_.end(), input_vertex);
  return plane_[static_cast<std::size_t>(it - vertices_.begin())];
}

std::optional<InputPatch> InputPatch::grow(const TriangleMesh& input,
                                           const std::vector<std::array<std::uint32_t, 3>>& neighbours,
                                           std::span<const std::uint32_t> seeds, int layers,
                                           std::size_t max_triangles) {
  std::unordered_set<std::uint32_t> in;
  std::vector<std::uint32_t> tris;
  auto add = [&](std::uint32_t t) {
    if (t != kNoIndex && in.insert(t).second) tris.push_back(t);
  };
  for (std::uint32_t t : seeds) add(t);
  if (tris.empty()) return std::nullopt;
  for (int layer = 0; layer < layers; ++layer) {
    const std::size_t end = tris.size();
    for (std::size_t i = 0; i < end; ++i)
      for (std::uint32_t n : neighbours[tris[i]]) add(n);
    if (tris.size() > max_triangles) return std::nullopt;
  }
  // Boundary loops: each boundary edge a -> b (as its triangle runs) is the
  // next of the loop at a. A vertex with two outgoing boundary edges makes
  // the patch no disk.
  std::vector<std::uint32_t> loop;  // the outer loop's vertices, in order
  for (int round = 0;; ++round) {
    std::unordered_map<std::uint32_t, std::uint32_t> next;
    std::unordered_map<std::uint32_t, std::uint32_t>
        across_of;  // boundary edge start -> the triangle across (or kNoIndex)
    for (std::uint32_t t : tris)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t n = neighbours[t][k];
        if (n != kNoIndex && in.count(n)) continue;
        const std::uint32_t a = input.triangles[t][k], b = input.triangles[t][(k + 1) % 3];
        if (!next.emplace(a, b).second) return std::nullopt;
        across_of.emplace(a, n);
      }
    if (next.empty()) return std::nullopt;  // a closed surface, not a disk
    // Split into loops; the longest (in length) is the outer one.
    std::unordered_set<std::uint32_t> visited;
    std::vector<std::vector<std::uint32_t>> loops;
    std::vector<double> lengths;
    std::vector<std::uint32_t> starts;
    for (const auto& [a, b] : next) starts.push_back(a);
    std::sort(starts.begin(), starts.end());  // deterministic
    for (std::uint32_t a0 : starts) {
      if (visited.count(a0)) continue;
      loops.emplace_back();
      double length = 0;
      for (std::uint32_t a = a0; !visited.count(a);) {
        visited.insert(a);
        loops.back().push_back(a);
        const auto it = next.find(a);
        if (it == next.end()) return std::nullopt;  // open chain: not manifold here
        length += norm(input.positions[it->second] - input.positions[a]);
        a = it->second;
      }
      lengths.push_back(length);
    }
    const std::size_t outer =
        static_cast<std::size_t>(std::max_element(lengths.begin(), lengths.end()) - lengths.begin());
    if (loops.size() == 1) {
      loop = std::move(loops[0]);
      break;
    }
    if (round == kFillRounds) return std::nullopt;
    // Fill the holes by the triangles across their edges; a hole bounded
    // by the input's own boundary cannot be filled: no disk.
    for (std::size_t l = 0; l < loops.size(); ++l) {
      if (l == outer) continue;
      for (std::uint32_t a : loops[l]) {
        const std::uint32_t n = across_of.at(a);
        if (n == kNoIndex) return std::nullopt;
        add(n);
      }
    }
    if (tris.size() > max_triangles) return std::nullopt;
  }
  // A disk with one boundary loop: Euler characteristic 1 (checked below).
  InputPatch patch;
  patch.input_ = &input;
  std::sort(tris.begin(), tris.end());
  patch.triangles_ = tris;
  for (std::uint32_t t : tris)
    for (std::uint32_t v : input.triangles[t]) patch.vertices_.push_back(v);
  std::sort(patch.vertices_.begin(), patch.vertices_.end());
  patch.vertices_.erase(std::unique(patch.vertices_.begin(), patch.vertices_.end()), patch.vertices_.end());
  // The patch in local vertex indices (patch.vertices_ order).
  auto local = [&](std::uint32_t v) {
    return static_cast<std::uint32_t>(std::lower_bound(patch.vertices_.begin(), patch.vertices_.end(), v) -
                                      patch.vertices_.begin());
  };
  std::vector<Triangle> local_triangles;
  local_triangles.reserve(tris.size());
  for (std::uint32_t t : tris) {
    const Triangle& u = input.triangles[t];
    local_triangles.push_back({local(u[0]), local(u[1]), local(u[2])});
  }
  const auto chi = static_cast<long long>(patch.vertices_.size()) -
                   static_cast<long long>(edge_census(local_triangles, patch.vertices_.size()).edges) +
                   static_cast<long long>(tris.size());
  if (chi != 1) return std::nullopt;
  std::vector<Vec3d> local_positions;
  local_positions.reserve(patch.vertices_.size());
  for (std::uint32_t v : patch.vertices_) local_positions.push_back(input.positions[v]);
  std::vector<std::uint32_t> local_loop;
  local_loop.reserve(loop.size());
  for (std::uint32_t v : loop) local_loop.push_back(local(v));
  // The least squares conformal map where it is one to one; else the mean
  // value map onto the unit circle (one to one by Floater's theorem).
  if (std::optional<std::vector<PlanePoint>> conformal = conformal_map(local_positions, local_triangles, local_loop);
      conformal && one_to_one(local_positions, local_triangles, local_loop, *conformal)) {
    patch.plane_ = std::move(*conformal);
    return patch;
  }
  // The loop onto the unit circle by arc length, counter-clockwise (the
  // loop runs as its triangles do, so they come out counter-clockwise).
  double total = 0;
  std::vector<double> at(loop.size(), 0.0);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    at[i] = total;
    total += norm(input.positions[loop[(i + 1) % loop.size()]] - input.positions[loop[i]]);
  }
  if (!(total > 0)) return std::nullopt;
  std::vector<std::optional<PlanePoint>> fixed(patch.vertices_.size());
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double angle = 2.0 * std::numbers::pi * at[i] / total;
    fixed[local_loop[i]] = PlanePoint{std::cos(angle), std::sin(angle)};
  }
  std::optional<std::vector<PlanePoint>> plane =
      tutte_embedding(patch.vertices_.size(), local_triangles, fixed, local_positions);
  if (!plane) return std::nullopt;
  patch.plane_ = std::move(*plane);
  return patch;
}

std::optional<PlanePoint> InputPatch::to_plane(std::uint32_t t, Vec3d p) const {
  if (!std::binary_search(triangles_.begin(), triangles_.end(), t)) return std::nullopt;
  const Triangle& u = input_->triangles[t];
  const std::optional<std::array<double, 3>> w =
      barycentric(input_->positions[u[0]], input_->positions[u[1]], input_->positions[u[2]], p);
  if (!w) return std::nullopt;
  PlanePoint q;
  for (int k = 0; k < 3; ++k) {
    const PlanePoint c = plane_of(u[k]);
    q.u += (*w)[k] * c.u;
    q.v += (*w)[k] * c.v;
  }
  return q;
}

std::optional<Vec3d> InputPatch::to_surface(PlanePoint q) const {
  // The triangle where q's smallest barycentric coordinate is largest (q
  // inside it if that is >= 0; a little below 0 on a shared edge).
  constexpr double kTolerance = -1e-9;
  double best = -std::numeric_limits<double>::infinity();
  std::optional<Vec3d> out;
  for (std::uint32_t t : triangles_) {
    const Triangle& u = input_->triangles[t];
    const PlanePoint a = plane_of(u[0]), b = plane_of(u[1]), c = plane_of(u[2]);
    const double area = orient2(a, b, c);
    if (!(area > 0)) continue;
    const double wa = orient2(q, b, c) / area, wb = orient2(a, q, c) / area, wc = 1.0 - wa - wb;
    const double low = std::min({wa, wb, wc});
    if (!std::isfinite(low)) continue;
    if (low <= best) continue;
    best = low;
    out = wa * input_->positions[u[0]] + wb * input_->positions[u[1]] + wc * input_->positions[u[2]];
  }
  if (best < kTolerance) return std::nullopt;
  return out;
}

std::optional<std::vector<PlanePoint>> tutte_embedding(std::size_t n, std::span<const Triangle> triangles,
                                                       std::span<const std::optional<PlanePoint>> fixed,
                                                       std::span<const Vec3d> positions) {
  std::vector<std::uint32_t> unknown(n, kNoIndex);
  std::uint32_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!fixed[i]) unknown[i] = m++;
  std::vector<PlanePoint> out(n);
  for (std::size_t i = 0; i < n; ++i)
    if (fixed[i]) out[i] = *fixed[i];
  if (m == 0) return out;
  // Every free vertex must reach a fixed one (else the system is singular,
  // which a factorization might not report in floating point).
  {
    std::vector<std::vector<std::uint32_t>> adjacent(n);
    for (const Triangle& t : triangles)
      for (int k = 0; k < 3; ++k) {
        adjacent[t[k]].push_back(t[(k + 1) % 3]);
        adjacent[t[(k + 1) % 3]].push_back(t[k]);
      }
    std::vector<char> reached(n, 0);
    std::vector<std::uint32_t> stack;
    for (std::uint32_t i = 0; i < n; ++i)
      if (fixed[i]) {
        reached[i] = 1;
        stack.push_back(i);
      }
    while (!stack.empty()) {
      const std::uint32_t x = stack.back();
      stack.pop_back();
      for (std::uint32_t y : adjacent[x])
        if (!reached[y]) {
          reached[y] = 1;
          stack.push_back(y);
        }
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!reached[i]) return std::nullopt;
  }
  // Weights per directed edge (x, y): 1 (uniform), or Floater's mean value
  // weight tan(a/2)/|y - x| summed over the angles a at x of the triangles
  // on the edge (positive wherever the triangles have area); a row with a
  // degenerate weight falls back to uniform.
  std::unordered_map<std::uint64_t, double> weight;  // key: x << 32 | y
  std::vector<char> uniform(n, positions.empty() ? 1 : 0);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t x = t[k], y = t[(k + 1) % 3], z = t[(k + 2) % 3];
      if (positions.empty()) {
        weight[directed_edge_key(x, y)] = 1.0;
        weight[directed_edge_key(y, x)] = 1.0;
        continue;
      }
      const Vec3d e1 = positions[y] - positions[x], e2 = positions[z] - positions[x];
      const double l1 = norm(e1), l2 = norm(e2);
      const double angle = std::atan2(norm(cross(e1, e2)), dot(e1, e2));
      const double half = std::tan(0.5 * angle);
      if (!(l1 > 0) || !(l2 > 0) || !(half > 0) || !std::isfinite(half)) uniform[x] = 1;
      weight[directed_edge_key(x, y)] += l1 > 0 ? half / l1 : 0.0;
      weight[directed_edge_key(x, z)] += l2 > 0 ? half / l2 : 0.0;
    }
  std::vector<std::uint64_t> keys;
  keys.reserve(weight.size());
  for (const auto& [key, w] : weight) keys.push_back(key);
  std::sort(keys.begin(), keys.end());  // deterministic sums
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 2);
  std::vector<double> degree(m, 0.0);
  for (std::uint64_t key : keys) {
    const auto x = static_cast<std::uint32_t>(key >> 32), y = static_cast<std::uint32_t>(key & 0xffffffffu);
    if (unknown[x] == kNoIndex) continue;
    const double w = uniform[x] ? 1.0 : weight[key];
    if (!(w > 0) || !std::isfinite(w)) return std::nullopt;
    degree[unknown[x]] += w;
    if (unknown[y] != kNoIndex) {
      entries.emplace_back(unknown[x], unknown[y], -w);
    } else {
      rhs(unknown[x], 0) += w * out[y].u;
      rhs(unknown[x], 1) += w * out[y].v;
    }
  }
  for (std::uint32_t i = 0; i < m; ++i) {
    if (degree[i] == 0) return std::nullopt;
    entries.emplace_back(i, i, degree[i]);
  }
  Eigen::SparseMatrix<double> a(m, m);
  a.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(a);
  if (solver.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success) return std::nullopt;
  for (std::size_t i = 0; i < n; ++i)
    if (unknown[i] != kNoIndex) {
      out[i] = {x(unknown[i], 0), x(unknown[i], 1)};
      if (!std::isfinite(out[i].u) || !std::isfinite(out[i].v)) return std::nullopt;
    }
  return out;
}

}  // namespace nmc
