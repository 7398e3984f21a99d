// nmc/metric.h — METRO-style surface-to-surface error.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998).
//
// measure_error(A, B) samples A (every referenced vertex, then `samples`
// area-uniform random points on its faces), finds for each sample
// the exact distance to the nearest point of B's surface (BVH query, exact
// point–triangle distance in double precision), and does the same from B to
// A. The symmetric figures are the larger of the two one-sided ones. Relative
// figures divide by A's bounding-box diagonal (the reference mesh is A), and
// PSNR = 20·log10(diag / symmetric RMS). Unreferenced vertices are ignored.
// Deterministic for a given seed; the work is split over `threads` threads
// (0 = all cores) in a way that does not change the result.
//
// Details of the sample set and of the distances:
// - The mean and the RMS are over the face points only: they estimate the
//   surface integrals (METRO's mean distance is the integral of the
//   distance over the surface divided by its area), which the vertices, a
//   set of zero area, would bias by their share of the samples (a remesh
//   whose vertices lie on the input measured 82.9 / 83.9 / 84.3 dB with
//   0.3 / 1 / 3 M samples that way, 84.41 / 84.45 / 84.45 dB this way).
//   The maximum is over every sample, vertices included:
//   OneSidedError::samples = referenced vertices + samples.
// - Face points are area-uniform; zero-area faces are never sampled (as
//   targets they count, as the segments they are).
// - A face point on a triangle that the other mesh also has (the same three
//   corner positions, in any order) has distance exactly 0, so d(A, A) = 0
//   and its PSNR is +inf rather than the rounding of the sample points.
// - measure_one_sided(A, B) equals measure_error(A, B).a_to_b bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc {

struct MetricOptions {
  std::size_t samples = 1'000'000;  // area-uniform face points per direction (besides the vertices); >= 1
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0: std::thread::hardware_concurrency()
  Status validate() const;
};

struct OneSidedError {
  std::size_t samples = 0;
  double mean = 0, rms = 0, max = 0;  // absolute distances
};

struct ErrorReport {
  OneSidedError a_to_b, b_to_a;
  double diag = 0;                    // A's bounding-box diagonal
  double mean = 0, rms = 0, max = 0;  // symmetric: max of the two directions
  double mean_rel() const { return mean / diag; }
  double rms_rel() const { return rms / diag; }
  double max_rel() const { return max / diag; }
  // +infinity when the meshes coincide.
  double psnr_db() const;
};

// InvalidArgument for bad options (samples 0 or above 2^40, threads above
// 1024); InvalidMesh when A or B has no face of positive area, an index out
// of range or a non-finite referenced coordinate; ResourceLimit when memory
// runs out. Never throws.
Result<ErrorReport> measure_error(const TriangleMesh& a, const TriangleMesh& b, const MetricOptions& options = {});

// One direction only: distances from samples of `from` to the surface of `to`.
Result<OneSidedError> measure_one_sided(const TriangleMesh& from, const TriangleMesh& to,
                                        const MetricOptions& options = {});

}  // namespace nmc
