// Base domain by half-edge collapses, with a MAPS-style parameterization of
// every input vertex over the base mesh maintained through the collapses.
//
// This work is based on: Garland, Heckbert, "Surface Simplification Using
// Quadric Error Metrics" (1997); Lee, Sweldens, Schröder, Cowsar, Dobkin,
// "MAPS: Multiresolution Adaptive Parameterization of Surfaces" (1998).
//
// A collapse moves vertex v onto its neighbour u (half-edge: u keeps its
// position, so base vertices are input vertices on the surface). Before it,
// v's 1-ring is flattened conformally (z^a: radii raised to the power a and
// angles scaled by a = 2π/θ_total, or π/θ_total on the boundary); the ring
// is retriangulated as the fan from u; every input vertex parameterized in
// the old star (v included, at the origin) is relocated into the fan and
// gets new barycentric coordinates. A collapse is refused when it would
// change the topology (link condition), move the boundary, push a valence
// out of [3, kMaxValence], flip or sliver a face in 3D, or fold the fan in
// the flattened chart (so the parameterization stays bijective).
//
// Then the base vertices are relaxed for well-shaped base triangles: each
// interior base vertex moves, in its flattened star, to the input vertex
// nearest the centroid of its ring (so base vertices remain input vertices at
// corners), when that raises the star's worst triangle quality and keeps
// features (Guskov et al., "Normal Meshes" (2000), base domain relaxation).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc {

// An input vertex's place on the base: a base face and barycentric
// coordinates (>= 0, summing to 1) with respect to that face's corners.
struct BaseParam {
  std::uint32_t face = 0;
  std::array<double, 3> bary{1, 0, 0};
};

struct SimplifyOptions {
  std::size_t target_vertices = 0;  // 0: automatic (about sqrt(V)/2, at least what the topology needs)
  int max_valence = 12;
  // Sweeps of base relaxation after the collapses (0: none). Chosen before
  // the feature guard had its curvature term (remesh PSNR, automatic base,
  // against none): 1 / 2 / 4 sweeps fertility +0.20 / +0.35 / -0.95 dB,
  // fandisk +1.54 / +1.56 / +1.56, dinosaur +0.37 / +0.40 / +0.37; each sweep
  // only raises the local worst quality, and more of them drift on the
  // small fertility. docs/RESULTS.md §3 has the table with the final rule.
  int relax_sweeps = 2;
  // Feature edges: an interior edge whose two faces' normals differ by more
  // than this angle (degrees; 0: none) adds, at both its ends, the plane
  // through it perpendicular to each of its faces, as the boundary's edges
  // do (weight kFeatureWeight · |e|²): a collapse that takes a vertex off the
  // crease costs as much as moving the boundary. Then the base's edges
  // follow the creases, and piercing from its faces stays on one side.
  double feature_angle_deg = 0;
};

struct BaseDomain {
  TriangleMesh base;                         // positions are input positions
  std::vector<std::uint32_t> base_to_input;  // base vertex -> input vertex
  std::vector<BaseParam> params;             // per input vertex
  std::size_t collapses = 0;
  std::size_t relax_moves = 0;  // base vertex moves made by the relaxation
};

// The input must be a clean oriented manifold (every vertex referenced, no
// repeated-index face). InvalidMesh otherwise.
Result<BaseDomain> simplify_to_base(const TriangleMesh& input, const SimplifyOptions& options);

}  // namespace nmc
