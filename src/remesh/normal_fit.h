// Least-squares normal offsets for a normal remesh.
//
// Piercing puts every vertex on the input, but a piecewise-linear surface
// through points of a curved (or noisy) surface is not its best L2
// approximation: its faces are chords, on one side of the surface over most
// of their area. The fit moves every interior odd vertex along its frame
// normal so that the remesh's leaf faces come closer to the input in the
// integrated squared distance, and keeps the remesh a normal mesh.
//
// Each iteration (an ICP-style Gauss–Newton step, as in Hoppe et al., "Mesh
// Optimization" (1993), on one scalar per vertex):
// 1. Residuals. E = Σ_faces ∫ |x − π(x)|² dA, π(x) the input point nearest
//    x, held fixed within the iteration and evaluated at a fixed barycentric
//    lattice per face. For a vertex v alone, the others fixed, the
//    minimizing step along its frame normal n_v is δ_v = Σ w_s b_sv (e_s ·
//    n_v) / Σ w_s b_sv², with w_s the face area, b_sv the sample's
//    barycentric weight of v and e_s = π(x_s) − x_s. The steps of all
//    vertices are taken together (Jacobi), damped by kDamping and clamped
//    to kMaxStepRatio × the vertex's mean incident edge length; samples
//    farther from the input than kFarSample × their face's longest edge are
//    ignored (another sheet of the surface).
// 2. Synthesis. Vertices are then placed coarse to fine, each on the line
//    through its *new* Butterfly prediction along its *new* frame normal, at
//    the normal coordinate of its target (position + δ_v n_v), with its
//    tangential detail coordinates unchanged. So every detail keeps its
//    tangential parts (a pierced vertex's stay zero: one scalar per vertex),
//    whatever the coarser vertices did.
// 3. Guard. A face that the synthesis turned over (more than 90° from the
//    input's smoothed normal near it, or from its own pre-fit normal if it
//    was turned over before: a thin face whose corners move apart along
//    different normals) freezes its corners: their steps are dropped from
//    then on and the synthesis runs again. A frozen vertex still follows
//    its prediction; if all of a turned face's corners are frozen, the
//    vertices their stencils and frames read are frozen too, and so on
//    upwards (frozen all the way up, the face is back where it was). If a
//    face is still turned over after kGuardAttempts syntheses, the
//    iteration is undone and the fit stops: the fit never turns a face
//    over.
// Base vertices (the scale coefficients) and boundary vertices (which lie on
// the input's boundary curve, a strip the face samples do not see) keep
// their positions.
//
// Deterministic: the faces are split into a fixed number of chunks whatever
// the thread count, and the per-vertex sums are combined in chunk order.
#pragma once

#include <cstddef>
#include <vector>

#include "mesh/semi_regular_mesh.h"
#include "nmc/mesh.h"
#include "nmc/status.h"
#include "remesh/input_surface.h"

namespace nmc {

struct NormalFitOptions {
  int iterations = 3;    // Gauss–Newton steps; 0: no fit (bunny: 1 / 3 / 6 steps 83.32 / 84.98 / 85.04 dB)
  unsigned threads = 2;  // workers (the result does not depend on it)
};

struct NormalFitStats {
  std::size_t moved_vertices = 0;         // vertices the fit may move (interior odd vertices)
  double rms_offset = 0, max_offset = 0;  // absolute moves, over those vertices
  std::size_t frozen_vertices = 0;        // stopped because a step turned a face over
};

// 1 for each vertex of `mesh` that the fit moves (interior odd vertices), else 0.
std::vector<char> movable_vertices(const SemiRegularMesh& mesh);

// Fits (mesh, positions) to `input` as above.
// \pre positions.size() == mesh.num_vertices().
NormalFitStats fit_normal_offsets(const InputSurface& input, const SemiRegularMesh& mesh, std::vector<Vec3d>& positions,
                                  const NormalFitOptions& options = {});

}  // namespace nmc
