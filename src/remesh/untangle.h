// Untangling: the remesher's last step against faces turned over.
//
// Piercing keeps every vertex's parameter inside its split diamond, and the
// fold repair (Remesher::unfold) moves new vertices whose faces turn over,
// but some output faces still turn over against the input: where the
// parameterization is compressed, the fold is already in the coarse levels
// and every descendant inherits it (bunny, 2026-12-21: 101 flipped faces,
// corners born at levels 2 to 6). This step works on the finished remesh:
// 1. Single moves. For each flipped face, each movable corner (any vertex
//    not on the boundary) tries, if it is a normal vertex, steps along its
//    own line of kLineSteps times its mean ring edge both ways (it stays
//    normal); if none turns fewer faces over, the input points nearest to
//    x + a (c − x), a = 1/4, 1/2, 3/4, 1, and those points themselves
//    unprojected, with x the vertex and c the centroid of its ring; if none
//    helps either, the input points nearest to the vertex reflected through
//    the face's opposite edge, at 1/4 and 1/2 of its distance from it on the
//    other side. Up to kSingleRounds (4) passes, while one moves something.
// 2. Cluster smoothing, kSmoothPasses (3) passes. The corners of the faces
//    still flipped, grown by two rings, form clusters; each cluster's movable vertices take up to
//    kSmoothIterations steps towards the input point nearest the midpoint of
//    themselves and their ring's centroid, and the step count that turns the
//    fewest faces over is kept if it turns fewer than before.
// 3. Max-min-area moves. For each face still flipped, each movable corner
//    tries the points of kernel_point.h: the point of the plane through it
//    orthogonal to the input's normal there where the smallest signed area
//    of its faces is largest, the areas measured along that normal or along
//    the input's normal at each face's centroid (as the flipped-face test
//    does); each point on the input and, with the fit, as it is. Up to
//    kSingleRounds passes, as in 1.
// 4. Region re-embeddings (UntangleOptions::reembed_regions). For each face
//    still flipped, the regions of 1 to
//    10 rings around it (their vertices all movable; the faces around them
//    a disk with the next ring as its boundary) are drawn again: the input
//    triangles nearest the region's vertices, grown by two layers, are
//    flattened onto a disk (patch_flatten.h: mean value weights, boundary on
//    the circle); the region's outer ring is fixed where its vertices fall
//    there, the inner vertices go to Tutte's (uniform) embedding inside it,
//    mended by max-min-area moves in the plane where the ring is not convex
//    enough, and are taken back onto the input through the flattening. The
//    inner vertices become non-normal, and so do their readers outside the
//    region, which keep their positions (no followers here). Up to
//    kSingleRounds passes.
// Every move is kept only if it turns fewer faces over and keeps the L2
// error of the faces it changes within a bound (kErrorGrowth in
// untangle.cpp); of a vertex's candidates, the one with the fewest faces
// turned over, then the least added error, is kept.
// A moved vertex leaves its line: it becomes non-normal. Its descendants do
// not: every normal vertex whose Butterfly stencil or frame reads a moved
// vertex (and so on down the hierarchy) goes to the point of its new line
// nearest its old position, so its detail stays one normal scalar, and the
// test of a move counts the faces around every vertex it changed. A move is
// not made if it would raise the non-normal vertices above
// `max_non_normal_fraction` of the odd vertices (the remesher's normality
// budget; the bound is 10 %).
//
// Deterministic: faces and clusters are visited in index order, one thread.
#pragma once

#include <cstddef>
#include <vector>

#include "mesh/semi_regular_mesh.h"
#include "nmc/mesh.h"
#include "remesh/input_surface.h"

namespace nmc {

struct UntangleOptions {
  double max_non_normal_fraction = 0.10;
  // Keep every vertex on the input (a remesh without the fit): no steps
  // along a vertex's line, moved vertices only to input points, and a
  // descendant that follows goes to where its new line meets the input near
  // its old position (a move whose descendants cannot is not made).
  bool on_surface = false;
  // Stage 4, the region re-embedding. It makes every vertex of a region and
  // its readers outside non-normal, which costs bits when the remesh is
  // coded: the coding remeshes of the bench (2026-12-21) fell from 68 to 10
  // flipped faces on feline and from 67 to 32 on bunny, but their Butterfly
  // curves lost up to 0.70 and 0.40 dB (feline at 4 bpv, bunny at 1.5).
  // Off by default: the remesher turns it on for BaseChoice::Remesh.
  bool reembed_regions = false;
};

struct UntangleStats {
  std::size_t flipped_before = 0, flipped_after = 0;  // output faces turned over (InputSurface::turned_over)
  std::size_t moved_vertices =
      0;  // distinct vertices moved off their lines (odd ones now non-normal) or base vertices moved
  std::size_t followed_vertices = 0;  // distinct others moved along their lines (line moves, descendants following)
  std::size_t non_normal_added = 0;   // odd vertices flagged non-normal by the moves
};

// Untangles (mesh, positions) against `input` as above; `non_normal` (one
// flag per vertex, 1 = not on its line) gains the moved vertices.
// \pre positions.size() == non_normal.size() == mesh.num_vertices(), mesh canonical.
UntangleStats untangle_flipped_faces(const InputSurface& input, const SemiRegularMesh& mesh,
                                     std::vector<Vec3d>& positions, std::vector<char>& non_normal,
                                     const UntangleOptions& options = {});

}  // namespace nmc
