// Least-squares normal offsets of a normal remesh; see normal_fit.h for the
// method.
//
// This work is based on: Hoppe, DeRose, Duchamp, McDonald, Stuetzle, "Mesh
// Optimization" (1993) — fitting a mesh to a surface by alternating
// nearest-point projection and linear least squares; Guskov, Vidimče,
// Sweldens, Schröder, "Normal Meshes" (2000) — one scalar per vertex.
#include "remesh/normal_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <future>
#include <memory>

#include "wavelet/stencil.h"

namespace nmc {
namespace {

// Sample points per face: the centroids of the 16 sub-triangles of the
// face's 4 x 4 subdivision that point the face's way (10 points, none on an
// edge or a corner, weights equal): a lattice fine enough to see the
// chord's bulge and the input's creases inside a leaf face.
constexpr int kLattice = 4;
constexpr double kDamping = 0.5;
constexpr double kMaxStepRatio = 0.25;  // × the mean incident edge, per iteration
constexpr double kFarSample = 2.0;      // × the face's longest edge: another sheet
// Re-syntheses per iteration when a step turned a face over.
constexpr int kGuardAttempts = 16;
// Fixed chunks of the face list (the result is the same for any thread count).
constexpr std::size_t kChunks = 4;

std::vector<std::array<double, 3>> lattice_samples() {
  std::vector<std::array<double, 3>> out;
  for (int i = 0; i < kLattice; ++i)
    for (int j = 0; i + j < kLattice; ++j) {
      const double b0 = (i + 1.0 / 3.0) / kLattice, b1 = (j + 1.0 / 3.0) / kLattice;
      out.push_back({b0, b1, 1.0 - b0 - b1});
    }
  return out;
}

}  // namespace

std::vector<char> movable_vertices(const SemiRegularMesh& mesh) {
  const std::size_t nv = mesh.num_vertices(), nb = mesh.num_base_vertices();
  std::vector<char> out(nv, 0);
  for (std::size_t v = nb; v < nv; ++v) out[v] = !mesh.is_boundary_vertex(static_cast<std::uint32_t>(v));
  return out;
}

NormalFitStats fit_normal_offsets(const InputSurface& input, const SemiRegularMesh& mesh, std::vector<Vec3d>& positions,
                                  const NormalFitOptions& options) {
  NormalFitStats stats;
  const std::vector<char> movable = movable_vertices(mesh);
  for (char m : movable) stats.moved_vertices += m != 0;
  if (options.iterations <= 0 || stats.moved_vertices == 0) return stats;
  const std::size_t nv = positions.size(), nb = mesh.num_base_vertices();

  // Vertices in id order are coarse to fine (canonical hierarchy), so one
  // forward sweep re-synthesizes them. The local details, the frame normals
  // and the offset bounds are taken at the start.
  std::vector<std::uint32_t> order(nv - nb);
  for (std::size_t v = nb; v < nv; ++v) order[v - nb] = static_cast<std::uint32_t>(v);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return mesh.birth_level(a) < mesh.birth_level(b); });
  Stencil scratch;
  std::vector<Vec3d> local(nv), normal(nv);
  for (std::uint32_t v : order) {
    const int level = mesh.birth_level(v) - 1;
    const EdgeRef e = mesh.parent_edge(v);
    const Frame frame = local_frame(mesh, level, e, positions);
    local[v] = frame.to_local(positions[v] - butterfly_predict(mesh, level, e, positions, scratch));
    normal[v] = frame.n;
  }
  const std::vector<Vec3d> start(positions);
  const std::vector<Triangle> leaves = mesh.extract(std::span<const Vec3d>(positions)).triangles;
  std::vector<double> bound(nv, 0), edges(nv, 0);
  for (const Triangle& t : leaves)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      const double length = norm(positions[b] - positions[a]);
      bound[a] += length;
      bound[b] += length;
      edges[a] += 1;
      edges[b] += 1;
    }
  for (std::size_t v = 0; v < nv; ++v) bound[v] = edges[v] > 0 ? kMaxStepRatio * bound[v] / edges[v] : 0;
  std::vector<Triangle> faces;
  for (const Triangle& t : leaves)
    if (movable[t[0]] || movable[t[1]] || movable[t[2]]) faces.push_back(t);

  const std::vector<std::array<double, 3>> samples = lattice_samples();
  struct Sums {
    std::vector<double> num, den;
  };
  auto accumulate = [&](std::size_t begin, std::size_t end, Sums& out) {
    out.num.assign(nv, 0);
    out.den.assign(nv, 0);
    std::uint32_t hint = kNoIndex;
    for (std::size_t i = begin; i < end; ++i) {
      const Triangle& t = faces[i];
      const Vec3d p[3] = {positions[t[0]], positions[t[1]], positions[t[2]]};
      const double area = 0.5 * norm(cross(p[1] - p[0], p[2] - p[0]));
      if (!(area > 0)) continue;
      const double longest2 =
          std::max({squared_norm(p[1] - p[0]), squared_norm(p[2] - p[1]), squared_norm(p[0] - p[2])});
      for (const auto& b : samples) {
        const Vec3d x = b[0] * p[0] + b[1] * p[1] + b[2] * p[2];
        const Vec3d e = input.closest_point(x, hint) - x;
        if (!(squared_norm(e) <= kFarSample * kFarSample * longest2)) continue;  // NaN too
        for (int k = 0; k < 3; ++k) {
          if (!movable[t[k]]) continue;
          out.num[t[k]] += area * b[k] * dot(e, normal[t[k]]);
          out.den[t[k]] += area * b[k] * b[k];
        }
      }
    }
  };

  // The input's smoothed normal near each face, for the guard (the
  // flipped_faces measure of remesh.h: at the input point nearest the face's
  // centroid).
  auto face_normal = [&](const Triangle& t) {
    return cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]);
  };
  std::vector<Vec3d> surface_normal(faces.size());
  {
    std::uint32_t hint = kNoIndex;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const Triangle& t = faces[i];
      surface_normal[i] = input.smoothed_normal((positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3.0, hint);
      // A face already turned over before the fit (a fold of the remesh's
      // own) is judged against its own start instead.
      if (dot(face_normal(t), surface_normal[i]) < 0) surface_normal[i] = face_normal(t);
    }
  }
  std::vector<char> frozen(nv, 0);

  std::vector<Sums> sums(kChunks);
  std::vector<double> step(nv, 0);
  std::vector<Vec3d> previous, previous_normal;
  std::vector<double> previous_x(nv, 0);
  std::vector<std::uint32_t> ring, sources;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    // Chunks run `threads` at a time, each one sequentially with its own
    // hint (a hint never changes a query's answer).
    const std::size_t per_chunk = (faces.size() + kChunks - 1) / kChunks;
    for (std::size_t c = 0; c < kChunks;) {
      std::vector<std::future<void>> running;
      for (unsigned w = 1; w < std::max(1u, options.threads) && c + w < kChunks; ++w) {
        const std::size_t chunk = c + w;
        running.push_back(std::async(std::launch::async, [&, chunk] {
          accumulate(std::min(faces.size(), chunk * per_chunk), std::min(faces.size(), (chunk + 1) * per_chunk),
                     sums[chunk]);
        }));
      }
      accumulate(std::min(faces.size(), c * per_chunk), std::min(faces.size(), (c + 1) * per_chunk), sums[c]);
      for (auto& r : running) r.get();
      c += 1 + running.size();
    }
    // The nodal step: each vertex where its own faces want it, along its
    // frame normal.
    for (std::size_t v = 0; v < nv; ++v) {
      step[v] = 0;
      if (!movable[v]) continue;
      double num = 0, den = 0;
      for (const Sums& s : sums) {
        num += s.num[v];
        den += s.den[v];
      }
      if (den > 0) step[v] = std::clamp(kDamping * num / den, -bound[v], bound[v]);
    }
    previous = positions;
    previous_normal = normal;
    for (std::size_t v = 0; v < nv; ++v) previous_x[v] = local[v].x;
    // Freezes v if it may move; true if it was not frozen yet.
    auto freeze = [&](std::uint32_t v) {
      if (!movable[v] || frozen[v]) return false;
      frozen[v] = 1;
      ++stats.frozen_vertices;
      return true;
    };
    bool clean = false;
    for (int attempt = 0; attempt < kGuardAttempts; ++attempt) {
      // The nearest normal mesh, coarse to fine: each vertex on the line
      // through its new prediction along its new frame normal, at the
      // normal coordinate of its target, its tangential details unchanged
      // (zero for a pierced vertex). Base and boundary vertices stay.
      for (std::uint32_t v : order) {
        if (!movable[v]) continue;
        const int level = mesh.birth_level(v) - 1;
        const EdgeRef e = mesh.parent_edge(v);
        const Frame frame = local_frame(mesh, level, e, positions);
        const Vec3d s = butterfly_predict(mesh, level, e, positions, scratch);
        const Vec3d target = previous[v] + (frozen[v] ? 0.0 : step[v]) * previous_normal[v];
        local[v].x = dot(target - s, frame.n);
        positions[v] = s + frame.to_global(local[v]);
        normal[v] = frame.n;
      }
      std::size_t turned = 0, newly_frozen = 0;
      for (std::size_t i = 0; i < faces.size(); ++i) {
        const Triangle& t = faces[i];
        if (dot(face_normal(t), surface_normal[i]) >= 0) continue;
        ++turned;
        // Freeze the face's corners; if they all are frozen already (and
        // still moved), what places them moved: their stencils' and frames'
        // vertices, and so on upwards, one ring of sources per attempt.
        // Frozen all the way up, the face is back where it was.
        ring.assign(t.begin(), t.end());
        while (!ring.empty()) {
          std::size_t froze = 0;
          for (std::uint32_t u : ring) froze += freeze(u);
          if (froze > 0) {
            newly_frozen += froze;
            break;
          }
          sources.clear();
          for (std::uint32_t u : ring) {
            if (!movable[u]) continue;
            const int level = mesh.birth_level(u) - 1;
            const EdgeRef e = mesh.parent_edge(u);
            butterfly_stencil(mesh, level, e, scratch);
            for (const auto& [w, weight] : scratch) sources.push_back(w);
            for (std::uint32_t w : mesh.corners(level, e.face)) sources.push_back(w);
            const EdgeRef o = mesh.opposite(level, e);
            if (o.valid())
              for (std::uint32_t w : mesh.corners(level, o.face)) sources.push_back(w);
          }
          std::sort(sources.begin(), sources.end());
          sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
          ring.swap(sources);
        }
      }
      if (turned == 0) {
        clean = true;
        break;
      }
      if (newly_frozen == 0) break;
    }
    if (!clean) {
      // A face is still turned over: this iteration is undone and the fit
      // ends here, so the fit never turns a face over.
      positions = previous;
      normal = previous_normal;
      for (std::size_t v = 0; v < nv; ++v) local[v].x = previous_x[v];
      break;
    }
  }
  double sum2 = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!movable[v]) continue;
    const double d2 = squared_norm(positions[v] - start[v]);
    sum2 += d2;
    stats.max_offset = std::max(stats.max_offset, std::sqrt(d2));
  }
  stats.rms_offset = std::sqrt(sum2 / static_cast<double>(stats.moved_vertices));
  return stats;
}

}  // namespace nmc
