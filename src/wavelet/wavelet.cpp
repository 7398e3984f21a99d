// Butterfly and Loop wavelet transforms (see wavelet.h).
#include "wavelet/wavelet.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <string>

#include "wavelet/stencil.h"

namespace nmc {
namespace {

// Odd vertex v (born at level+1): the predicted point and frame from the
// level's positions.
Vec3d predict(const SemiRegularMesh& mesh, int level, EdgeRef e, WaveletTransform transform,
              std::span<const Vec3d> positions, Stencil& scratch) {
  if (transform == WaveletTransform::Butterfly) return butterfly_predict(mesh, level, e, positions, scratch);
  loop_odd_stencil(mesh, level, e, scratch);
  return apply_stencil(scratch, positions);
}

// For each vertex of level j that is a corner of a split face of level j:
// one (face, corner) handle to read its ring from; others have kNoIndex.
struct EvenHandle {
  std::uint32_t face = kNoIndex;
  int corner = 0;
};
std::vector<EvenHandle> even_handles(const SemiRegularMesh& mesh, int level, std::size_t num_even) {
  std::vector<EvenHandle> handles(num_even);
  for (std::uint32_t f = 0; f < mesh.num_faces(level); ++f) {
    if (!mesh.is_split(level, f)) continue;
    const Triangle& t = mesh.corners(level, f);
    for (int c = 0; c < 3; ++c)
      if (handles[t[c]].face == kNoIndex) handles[t[c]] = {f, c};
  }
  return handles;
}

}  // namespace

std::vector<std::size_t> level_vertex_offsets(const SemiRegularMesh& mesh) {
  std::vector<std::size_t> offsets(static_cast<std::size_t>(mesh.num_levels()) + 1, 0);
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) ++offsets[static_cast<std::size_t>(mesh.birth_level(v)) + 1];
  for (std::size_t j = 1; j < offsets.size(); ++j) offsets[j] += offsets[j - 1];
  offsets.erase(offsets.begin());  // offsets[j] = V_j
  return offsets;
}

namespace {

void inverse_level_with(const SemiRegularMesh& mesh, int level, WaveletTransform transform,
                        std::span<const std::size_t> offsets, std::vector<Vec3d>& level_positions,
                        std::span<const Vec3d> details) {
  const std::size_t v_begin = offsets[static_cast<std::size_t>(level)];
  const std::size_t v_end = offsets[static_cast<std::size_t>(level) + 1];
  const std::size_t base = mesh.num_base_vertices();
  std::vector<Vec3d> coarse(level_positions.begin(), level_positions.begin() + static_cast<std::ptrdiff_t>(v_begin));
  level_positions.resize(v_end);
  Stencil scratch;
  if (transform == WaveletTransform::Loop) {
    const std::vector<EvenHandle> handles = even_handles(mesh, level, v_begin);
    for (std::size_t v = 0; v < v_begin; ++v) {
      if (handles[v].face == kNoIndex) continue;  // not refined: identity row
      loop_even_stencil(mesh, level, handles[v].face, handles[v].corner, scratch);
      level_positions[v] = apply_stencil(scratch, coarse);
    }
  }
  for (std::size_t v = v_begin; v < v_end; ++v) {
    const EdgeRef e = mesh.parent_edge(static_cast<std::uint32_t>(v));
    const Vec3d p = predict(mesh, level, e, transform, coarse, scratch);
    const Frame frame = local_frame(mesh, level, e, coarse);
    level_positions[v] = p + frame.to_global(details[v - base]);
  }
}

}  // namespace

void inverse_level(const SemiRegularMesh& mesh, int level, WaveletTransform transform,
                   std::vector<Vec3d>& level_positions, std::span<const Vec3d> details) {
  inverse_level_with(mesh, level, transform, level_vertex_offsets(mesh), level_positions, details);
}

std::vector<Vec3d> inverse_transform(const SemiRegularMesh& mesh, const WaveletCoefficients& coefficients,
                                     WaveletTransform transform) {
  const std::vector<std::size_t> offsets = level_vertex_offsets(mesh);
  std::vector<Vec3d> positions = coefficients.scale;
  for (int level = 0; level < mesh.depth(); ++level)
    inverse_level_with(mesh, level, transform, offsets, positions, coefficients.details);
  return positions;
}

Result<WaveletCoefficients> forward_transform(const SemiRegularMesh& mesh, std::span<const Vec3d> positions,
                                              WaveletTransform transform) {
  if (positions.size() != mesh.num_vertices())
    return invalid_argument("forward_transform: " + std::to_string(positions.size()) + " positions for " +
                            std::to_string(mesh.num_vertices()) + " vertices");
  const std::vector<std::size_t> offsets = level_vertex_offsets(mesh);
  const std::size_t base = mesh.num_base_vertices();
  WaveletCoefficients out;
  out.details.resize(mesh.num_vertices() - base);
  Stencil scratch;
  // `fine` holds level-(j+1) positions of ids [0, V_{j+1}).
  std::vector<Vec3d> fine(positions.begin(), positions.end());
  for (int level = mesh.depth() - 1; level >= 0; --level) {
    const std::size_t v_begin = offsets[static_cast<std::size_t>(level)];
    const std::size_t v_end = offsets[static_cast<std::size_t>(level) + 1];
    std::vector<Vec3d> coarse(fine.begin(), fine.begin() + static_cast<std::ptrdiff_t>(v_begin));
    if (transform == WaveletTransform::Loop) {
      // Solve A·coarse = fine_even, A's rows: Loop's even rule for refined
      // vertices, identity for the others. A is neither symmetric nor
      // diagonally dominant at valence 3: sparse LU.
      const std::vector<EvenHandle> handles = even_handles(mesh, level, v_begin);
      std::vector<Eigen::Triplet<double>> triplets;
      triplets.reserve(v_begin * 7);
      for (std::size_t v = 0; v < v_begin; ++v) {
        const auto row = static_cast<int>(v);
        if (handles[v].face == kNoIndex) {
          triplets.emplace_back(row, row, 1.0);
          continue;
        }
        loop_even_stencil(mesh, level, handles[v].face, handles[v].corner, scratch);
        for (const auto& [u, w] : scratch) triplets.emplace_back(row, static_cast<int>(u), w);
      }
      const auto n = static_cast<Eigen::Index>(v_begin);
      Eigen::SparseMatrix<double> a(n, n);
      a.setFromTriplets(triplets.begin(), triplets.end());
      Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
      solver.compute(a);
      if (solver.info() != Eigen::Success)
        return internal_error("Loop analysis: factorization failed at level " + std::to_string(level));
      Eigen::MatrixXd rhs(n, 3);
      for (Eigen::Index v = 0; v < n; ++v)
        for (int c = 0; c < 3; ++c) rhs(v, c) = fine[static_cast<std::size_t>(v)][c];
      Eigen::MatrixXd x = solver.solve(rhs);
      if (solver.info() != Eigen::Success)
        return internal_error("Loop analysis: solve failed at level " + std::to_string(level));
      for (Eigen::Index v = 0; v < n; ++v)
        coarse[static_cast<std::size_t>(v)] = {x(v, 0), x(v, 1), x(v, 2)};
    }
    for (std::size_t v = v_begin; v < v_end; ++v) {
      const EdgeRef e = mesh.parent_edge(static_cast<std::uint32_t>(v));
      const Vec3d p = predict(mesh, level, e, transform, coarse, scratch);
      out.details[v - base] = local_frame(mesh, level, e, coarse).to_local(fine[v] - p);
    }
    fine = std::move(coarse);
  }
  out.scale = std::move(fine);
  return out;
}

}  // namespace nmc
