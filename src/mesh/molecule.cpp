// The embedded default mesh: an iso-surface of a sum of Gaussian blobs.
//
// This work is based on: Lorensen & Cline, "Marching Cubes" (1987), with the
// cubes split into tetrahedra (marching tetrahedra; the Freudenthal/Kuhn split
// into six tetrahedra around the main diagonal). The split is the same in
// every cube, so neighbouring cubes triangulate their shared faces alike and
// the extracted surface is closed and 2-manifold without the ambiguity tables
// of classic marching cubes. Like iso-surfaces from real scanners and solvers,
// its triangles are irregular, with many slivers where the surface passes
// close to a grid vertex.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "mesh/edge_key.h"
#include "nmc/generate.h"

namespace nmc {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a small, well-mixed deterministic PRNG.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

struct Atom {
  Vec3d center;
  double sigma;  // f contribution: exp(-|p - c|^2 / sigma^2)
};

// The iso-level: a lone atom's surface lies at |p − c| = sigma·sqrt(ln 2).
constexpr double kIsoLevel = 0.5;
// Crossing parameters are kept this far from the grid vertices, so that no
// triangle collapses to zero area while slivers remain.
constexpr double kMinCrossing = 1e-3;

std::vector<Atom> make_atoms(std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<Atom> atoms;
  // A ring of 8 atoms of radius 1: adjacent atoms merge (the sum at their
  // midpoint is ~0.97 > 0.5) while the ring's centre stays outside (~0.06),
  // which makes the surface a torus (genus 1) before side groups are added.
  const int ring = 8;
  for (int i = 0; i < ring; ++i) {
    double angle = 2 * std::numbers::pi * i / ring + rng.uniform(-0.08, 0.08);
    double radius = 1.0 + rng.uniform(-0.05, 0.05);
    atoms.push_back({{radius * std::cos(angle), radius * std::sin(angle), rng.uniform(-0.08, 0.08)},
                     0.45 + rng.uniform(-0.03, 0.03)});
  }
  // Side groups: pointing outward or up/down (never into the ring's hole),
  // bonded to a ring atom at a distance where the two blobs merge.
  for (int i = 0; i < ring; ++i) {
    if (rng.uniform() < 0.3) continue;
    const Atom& base = atoms[static_cast<std::size_t>(i)];
    Vec3d radial = Vec3d{base.center.x, base.center.y, 0.0};
    radial = radial / norm(radial);
    double tilt = rng.uniform(-1.1, 1.1);
    Vec3d dir = std::cos(tilt) * radial + Vec3d{0, 0, std::sin(tilt)};
    double sigma = rng.uniform(0.25, 0.38);
    double bond = 0.45 + rng.uniform(0.0, 0.2);
    Atom side{base.center + bond * dir, sigma};
    atoms.push_back(side);
    if (rng.uniform() < 0.5) {  // a second atom further out, a small chain
      double tilt2 = tilt + rng.uniform(-0.6, 0.6);
      Vec3d dir2 = std::cos(tilt2) * radial + Vec3d{0, 0, std::sin(tilt2)};
      atoms.push_back({side.center + (0.3 + rng.uniform(0.0, 0.1)) * dir2, rng.uniform(0.2, 0.3)});
    }
  }
  return atoms;
}

double field(const std::vector<Atom>& atoms, Vec3d p) {
  double f = 0;
  for (const Atom& a : atoms) f += std::exp(-squared_norm(p - a.center) / (a.sigma * a.sigma));
  return f;
}

}  // namespace

Status MoleculeOptions::validate() const {
  if (resolution < 8 || resolution > 1024)
    return invalid_argument("molecule resolution " + std::to_string(resolution) + " out of range [8, 1024]");
  return ok_status();
}

Result<TriangleMesh> generate_molecule(const MoleculeOptions& options) {
  NMC_RETURN_IF_ERROR(options.validate());
  const std::vector<Atom> atoms = make_atoms(options.seed);

  // Grid box: the atoms' box plus a margin where the field is < kIsoLevel,
  // so the surface is closed inside the grid.
  const double inf = std::numeric_limits<double>::infinity();
  Vec3d lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (const Atom& a : atoms)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], a.center[k] - 2.0 * a.sigma);
      hi[k] = std::max(hi[k], a.center[k] + 2.0 * a.sigma);
    }
  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double h = longest / options.resolution;
  std::array<int, 3> cells{};
  for (int k = 0; k < 3; ++k) cells[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo[k]) / h)));
  const int nx = cells[0] + 1, ny = cells[1] + 1, nz = cells[2] + 1;

  auto grid_index = [&](int i, int j, int k) { return static_cast<std::uint32_t>(i + nx * (j + ny * k)); };
  auto grid_point = [&](std::uint32_t g) {
    int i = static_cast<int>(g % static_cast<std::uint32_t>(nx));
    int j = static_cast<int>((g / static_cast<std::uint32_t>(nx)) % static_cast<std::uint32_t>(ny));
    int k = static_cast<int>(g / static_cast<std::uint32_t>(nx * ny));
    return Vec3d{lo.x + h * i, lo.y + h * j, lo.z + h * k};
  };
  std::vector<double> values(static_cast<std::size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::uint32_t g = grid_index(i, j, k);
        values[g] = field(atoms, grid_point(g));
      }
  // "Inside" is f >= iso, so no grid vertex lies exactly on the surface.
  auto inside = [&](std::uint32_t g) { return values[g] >= kIsoLevel; };

  TriangleMesh mesh;
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_on_edge;
  auto crossing = [&](std::uint32_t a, std::uint32_t b) {
    std::uint64_t key = undirected_edge_key(a, b);
    auto it = vertex_on_edge.find(key);
    if (it != vertex_on_edge.end()) return it->second;
    if (a > b) std::swap(a, b);  // the same edge always gives the same point
    double t = (kIsoLevel - values[a]) / (values[b] - values[a]);
    t = std::clamp(t, kMinCrossing, 1.0 - kMinCrossing);
    mesh.positions.push_back(grid_point(a) + t * (grid_point(b) - grid_point(a)));
    auto index = static_cast<std::uint32_t>(mesh.positions.size() - 1);
    vertex_on_edge.emplace(key, index);
    return index;
  };
  // Orient a triangle so its normal points along `outward`. Within a
  // tetrahedron the linear interpolant's level set is a plane separating the
  // inside corners from the outside ones, so the difference of their
  // centroids is a robust outward direction.
  auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, Vec3d outward) {
    const Vec3d &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c];
    if (dot(cross(pb - pa, pc - pa), outward) < 0) std::swap(b, c);
    mesh.triangles.push_back({a, b, c});
  };

  // The six tetrahedra of a cube: corner bits (x = 1, y = 2, z = 4); each
  // tetrahedron walks from corner 0 to corner 7 adding one axis at a time.
  static constexpr std::array<std::array<int, 3>, 6> kAxisOrders = {
      {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        auto corner = [&](int bits) {
          return grid_index(i + (bits & 1), j + ((bits >> 1) & 1), k + ((bits >> 2) & 1));
        };
        for (const auto& order : kAxisOrders) {
          std::array<std::uint32_t, 4> tet = {corner(0), corner(order[0]), corner(order[0] | order[1]), corner(7)};
          std::array<std::uint32_t, 4> in{}, out{};
          int num_in = 0, num_out = 0;
          for (std::uint32_t g : tet) {
            if (inside(g)) in[static_cast<std::size_t>(num_in++)] = g;
            else out[static_cast<std::size_t>(num_out++)] = g;
          }
          if (num_in == 0 || num_out == 0) continue;
          Vec3d in_sum, out_sum;
          for (int m = 0; m < num_in; ++m) in_sum += grid_point(in[static_cast<std::size_t>(m)]);
          for (int m = 0; m < num_out; ++m) out_sum += grid_point(out[static_cast<std::size_t>(m)]);
          const Vec3d outward = out_sum / num_out - in_sum / num_in;
          if (num_in == 1) {
            emit(crossing(in[0], out[0]), crossing(in[0], out[1]), crossing(in[0], out[2]), outward);
          } else if (num_in == 3) {
            emit(crossing(in[0], out[0]), crossing(in[1], out[0]), crossing(in[2], out[0]), outward);
          } else {
            // Two in, two out: the four crossings form the cycle
            // (in0,out0) (in0,out1) (in1,out1) (in1,out0); split it in two.
            std::uint32_t p = crossing(in[0], out[0]), q = crossing(in[0], out[1]);
            std::uint32_t r = crossing(in[1], out[1]), s = crossing(in[1], out[0]);
            emit(p, q, r, outward);
            emit(p, r, s, outward);
          }
        }
      }
  return mesh;
}

}  // namespace nmc
