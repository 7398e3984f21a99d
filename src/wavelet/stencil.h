// Prediction stencils and local frames shared by the wavelet transforms and
// the normal remesher. One piece of code: the remesher pierces along exactly
// the normal that the transform uses, so pierced vertices have zero
// tangential details.
//
// This work is based on: Zorin, Schröder, Sweldens, "Interpolating
// Subdivision for Meshes with Arbitrary Topology" (1996) — the modified
// Butterfly; Loop, "Smooth Subdivision Surfaces Based on Triangles" (1987);
// Khodakovsky, Schröder, Sweldens, "Progressive Geometry Compression" (2000)
// — local frames.
//
// Butterfly weights, for the odd vertex of edge (a, b) of level j, with c and
// d the third corners of the two incident faces and w1..w4 the "wing"
// corners across the four outer edges of those faces:
// - regular (a and b interior of valence 6, or on the boundary): a, b: 1/2;
//   c, d: 1/8; w1..w4: −1/16. A wing across a boundary edge is replaced by
//   the parallelogram reflection of the opposite corner (e.g. across (b, c)
//   in face (a, b, c): b + c − a), which keeps the stencil affine.
// - one interior endpoint v of valence K ≠ 6: 3/4·v + Σ_i s_i·e_i, e_0 the
//   other endpoint and e_i the ring of v in order; K = 3: (5/12, −1/12,
//   −1/12); K = 4: (3/8, 0, −1/8, 0); K ≥ 5: s_i = (1/4 + cos(2πi/K) +
//   1/2·cos(4πi/K))/K.
// - both endpoints interior and extraordinary: the average of the two.
// - boundary edge: the 4-point rule −1/16, 9/16, 9/16, −1/16 along the
//   boundary.
//
// Loop weights (Loop's original β_n = (5/8 − (3/8 + cos(2π/n)/4)²)/n):
// - odd interior: 3/8 (a + b) + 1/8 (c + d); odd on a boundary edge: 1/2 (a + b);
// - even interior of valence n: (1 − nβ_n)·v + β_n·Σ ring; even on the
//   boundary: 3/4·v + 1/8 (the two boundary neighbours).
//
// Local frame of the odd vertex of edge (a, b) of level j, from level-j
// positions only (the decoder has nothing else): n = the unit sum of the
// (area-weighted) normals of the edge's faces, t1 = b − a projected to the
// plane ⟂ n and normalized, t2 = n × t1. Degenerate inputs fall back to a
// deterministic perpendicular.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "mesh/semi_regular_mesh.h"

namespace nmc {

// A stencil as (vertex, weight) pairs; weights sum to 1.
using Stencil = std::vector<std::pair<std::uint32_t, double>>;

// The Butterfly stencil of edge e of `level`. Requires the restriction
// invariant (all level faces around e's endpoints present).
void butterfly_stencil(const SemiRegularMesh& mesh, int level, EdgeRef e, Stencil& out);
// The one-sided extraordinary weights s_0..s_{K−1} (centre weight 3/4).
std::vector<double> butterfly_extraordinary_weights(int valence);

// Loop stencils: odd vertex of edge e, and even vertex at corner `corner` of
// face f (the level-j position of that vertex at level j+1).
void loop_odd_stencil(const SemiRegularMesh& mesh, int level, EdgeRef e, Stencil& out);
void loop_even_stencil(const SemiRegularMesh& mesh, int level, std::uint32_t f, int corner, Stencil& out);
double loop_beta(int valence);

// Applies a stencil to positions.
Vec3d apply_stencil(const Stencil& stencil, std::span<const Vec3d> positions);

// Butterfly prediction, with a fast path for the regular interior case.
Vec3d butterfly_predict(const SemiRegularMesh& mesh, int level, EdgeRef e, std::span<const Vec3d> positions,
                        Stencil& scratch);

struct Frame {
  Vec3d n, t1, t2;
  Vec3d to_local(Vec3d d) const { return {dot(d, n), dot(d, t1), dot(d, t2)}; }
  Vec3d to_global(Vec3d c) const { return c.x * n + c.y * t1 + c.z * t2; }
};

// The local frame of the odd vertex of edge e of `level`, from `positions`
// (level-j positions of the edge's faces' corners).
Frame local_frame(const SemiRegularMesh& mesh, int level, EdgeRef e, std::span<const Vec3d> positions);

}  // namespace nmc
