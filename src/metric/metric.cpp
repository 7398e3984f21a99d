// metric.cpp — the public METRO facade: validate, scale, sample, measure.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998).
//
// Both meshes are copied with only their referenced vertices kept (every
// algorithm ignores unreferenced ones, and far-away unused vertices must not
// move the float BVH or the diagonal) and multiplied by one common power of
// two that brings every coordinate into [-1, 1]. A power-of-two scale is
// exact in binary floating point, so the distances computed on the copies,
// divided back, are the distances of the originals; the scale keeps the
// products in point_triangle far from overflow and lets the float BVH use a
// fixed absolute margin (see distance.h).
#include "nmc/metric.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "metric/distance.h"

namespace nmc {

Status MetricOptions::validate() const {
  if (samples < 1) return invalid_argument("metric: samples must be at least 1");
  // A ceiling well above any use (the CLI allows 2^32): it keeps the chunk
  // count and the sample counter far from overflow.
  if (samples > (std::size_t{1} << 40)) {
    return invalid_argument("metric: samples " + std::to_string(samples) + " out of range [1, 2^40]");
  }
  if (threads > 1024) return invalid_argument("metric: threads " + std::to_string(threads) + " out of range [0, 1024]");
  return ok_status();
}

double ErrorReport::psnr_db() const {
  if (rms == 0) return std::numeric_limits<double>::infinity();
  return 20.0 * std::log10(diag / rms);
}

namespace {

// Checks one mesh and returns the largest |coordinate| of its referenced
// vertices; InvalidMesh on a bad index, a non-finite coordinate or no face of
// positive area.
Result<double> check_mesh(const TriangleMesh& mesh, const char* name) {
  const std::string who = std::string("metric: mesh ") + name;
  if (mesh.triangles.empty()) return invalid_mesh(who + " has no faces");
  if (mesh.positions.size() > std::numeric_limits<std::uint32_t>::max()) {
    return resource_limit(who + " has more than 2^32 - 1 vertices");
  }
  double max_abs = 0;
  bool any_area = false;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    for (std::uint32_t v : t) {
      if (v >= mesh.positions.size()) {
        return invalid_mesh(who + ": face " + std::to_string(f) + " index " + std::to_string(v) + " out of range [0, " +
                            std::to_string(mesh.positions.size()) + ")");
      }
      const Vec3d& p = mesh.positions[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        return invalid_mesh(who + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
      }
      max_abs = std::max({max_abs, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    }
    if (!any_area) {
      const Vec3d& a = mesh.positions[t[0]];
      any_area = squared_norm(cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a)) > 0;
    }
  }
  // Checked after the scan so that a bad index is reported first. The cross
  // product may underflow for a mesh of microscopic size; those are rejected
  // too rather than measured wrong.
  if (!any_area) return invalid_mesh(who + " has no face of positive area");
  return max_abs;
}

// The mesh restricted to its referenced vertices (in their original order,
// so the sample sequence is unchanged by dropping the others), times `scale`.
TriangleMesh referenced_scaled_copy(const TriangleMesh& mesh, double scale) {
  constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(mesh.positions.size(), kUnused);
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) remap[v] = 0;
  }
  TriangleMesh out;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (remap[v] == kUnused) continue;
    remap[v] = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back(scale * mesh.positions[v]);
  }
  out.triangles.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) out.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  return out;
}

double referenced_diagonal(const TriangleMesh& mesh) {
  BoundingBox box;
  for (const Vec3d& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      box.min[k] = std::min(box.min[k], p[k]);
      box.max[k] = std::max(box.max[k], p[k]);
    }
  }
  return box.diagonal();
}

// 2^e with 2^e·max_abs in [0.5, 1): exact, and the common frame of both meshes.
double power_of_two_scale(double max_abs) {
  int exponent = 0;
  std::frexp(max_abs, &exponent);  // max_abs = m·2^exponent, m in [0.5, 1)
  return std::ldexp(1.0, -exponent);
}

unsigned thread_count(const MetricOptions& options) {
  if (options.threads != 0) return options.threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : hw;
}

struct Prepared {
  TriangleMesh from, to;
  double unscale = 1;
};

Result<Prepared> prepare(const TriangleMesh& from, const TriangleMesh& to, const char* from_name, const char* to_name) {
  NMC_ASSIGN_OR_RETURN(const double from_max, check_mesh(from, from_name));
  NMC_ASSIGN_OR_RETURN(const double to_max, check_mesh(to, to_name));
  const double scale = power_of_two_scale(std::max(from_max, to_max));
  Prepared p;
  p.from = referenced_scaled_copy(from, scale);
  p.to = referenced_scaled_copy(to, scale);
  p.unscale = 1 / scale;
  return p;
}

Result<OneSidedError> one_sided(const TriangleMesh& from, const TriangleMesh& to, const MetricOptions& options,
                                unsigned threads, double unscale) {
  return detail::one_sided_distance(from, to, options.samples, options.seed, threads, unscale);
}

}  // namespace

Result<OneSidedError> measure_one_sided(const TriangleMesh& from, const TriangleMesh& to,
                                        const MetricOptions& options) {
  try {
    NMC_RETURN_IF_ERROR(options.validate());
    NMC_ASSIGN_OR_RETURN(Prepared p, prepare(from, to, "from", "to"));
    return one_sided(p.from, p.to, options, thread_count(options), p.unscale);
  } catch (const std::bad_alloc&) {
    return resource_limit("metric: out of memory");
  } catch (const std::exception& e) {
    return internal_error(std::string("metric: unexpected exception: ") + e.what());
  }
}

Result<ErrorReport> measure_error(const TriangleMesh& a, const TriangleMesh& b, const MetricOptions& options) {
  try {
    NMC_RETURN_IF_ERROR(options.validate());
    NMC_ASSIGN_OR_RETURN(Prepared p, prepare(a, b, "A", "B"));
    const unsigned threads = thread_count(options);
    ErrorReport r;
    NMC_ASSIGN_OR_RETURN(r.a_to_b, one_sided(p.from, p.to, options, threads, p.unscale));
    NMC_ASSIGN_OR_RETURN(r.b_to_a, one_sided(p.to, p.from, options, threads, p.unscale));
    // The copy's diagonal times the inverse scale: the diagonal of A's
    // referenced vertices up to the rounding of one norm (powers of two are exact).
    r.diag = referenced_diagonal(p.from) * p.unscale;
    r.mean = std::max(r.a_to_b.mean, r.b_to_a.mean);
    r.rms = std::max(r.a_to_b.rms, r.b_to_a.rms);
    r.max = std::max(r.a_to_b.max, r.b_to_a.max);
    return r;
  } catch (const std::bad_alloc&) {
    return resource_limit("metric: out of memory");
  } catch (const std::exception& e) {
    return internal_error(std::string("metric: unexpected exception: ") + e.what());
  }
}

}  // namespace nmc
