// Untangling of a finished remesh's flipped faces (see untangle.h).
//
// This work is based on: Guskov, Vidimče, Sweldens, Schröder, "Normal
// Meshes" (2000) — normal vertices on the line through their Butterfly
// prediction along the frame normal, which the descendants of a moved vertex
// keep here.
#include "remesh/untangle.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <utility>

#include "mesh/boundary_edges.h"
#include "remesh/kernel_point.h"
#include "remesh/patch_flatten.h"
#include "wavelet/stencil.h"

namespace nmc {
namespace {

// Blends towards the ring centroid tried by a single move (untangle.h, 1).
constexpr double kSingleMoveBlends[] = {0.25, 0.5, 0.75, 1.0};
// Steps along a normal vertex's own line, times its mean ring edge, tried
// both ways before any move off the line.
// Skull: 92 -> 95 flipped faces but 1,292 -> 648 vertices moved off their
// lines; fandisk 77 flipped, 89 moved instead of 312.
constexpr double kLineSteps[] = {0.05, 0.1, 0.2, 0.35};
// On the surface (UntangleOptions::on_surface), a follower's new line must
// meet the input within this times the distance from its old position to its
// new prediction of the line's point nearest that position; farther, the hit
// may be another sheet.
constexpr double kMaxFollowRatio = 1.0;
// A single move where no step towards the ring's centroid helps tries the
// vertex reflected through its face's opposite edge (the line through it),
// at these fractions of its distance from that line on the other side. Measured (2026-12-21,
// flipped faces and PSNR; none: horse 85, 90.58 dB, skull 95, fandisk 77):
// 1/4 and 1/2: horse 56, 90.62 dB, skull 61, fandisk 47; with the whole
// reflection (1) too: horse 49 but 90.38 dB, skull 58, fandisk 41, and the folded
// sphere of untangle_test.cpp unfolded 4 dB farther from the sphere.
constexpr double kMirrorFractions[] = {0.25, 0.5};
// Cluster smoothing (untangle.h, 2): passes over the faces still flipped,
// rings the clusters grow by, and steps per cluster. Measured (2026-12-21,
// flipped faces after the whole step; no untangling: bunny 101, skull 305,
// fandisk 215): 3 passes, 1 ring, 10 steps: 32 / - / 76; 2 rings: 19 / 101 /
// 77; 2 rings and 20 steps: 19 / 100 / 77 (skull -0.1 dB); 6 passes: no
// change; 3 or 4 rings: skull 90 / 81 at 914 / 2,495 vertices moved (against
// 769) and -0.7 dB. With base vertices movable too (and the line moves
// first, below): bunny 12, skull 95, fandisk 77.
constexpr int kSmoothPasses = 3;
// Passes of single moves, each over the faces still flipped, until one makes
// no move.
constexpr int kSingleRounds = 4;
constexpr int kGrowRings = 2;
constexpr int kSmoothIterations = 10;
// A max-min-area move (untangle.h, 3) is kept only if the L2 error of the
// faces it changes (area times the mean squared distance of their edge
// midpoints and centroid from the input) stays within kErrorGrowth times
// what it was, plus kErrorFloor of the diagonal as a distance over a face of
// mean area, so that faces on the input may move at all; of the moves that
// turn the fewest faces over, the one that adds the least error is kept.
// Measured (2026-12-21): as the last stage, a bound of 2, 4 or none changes
// the flipped faces of skull / fandisk / horse / bunny by at most one and
// the PSNR by 0.01 dB; tried first among the single moves without the
// bound, these points lost fandisk 5.7 dB (with it: 78.70 dB, 34 faces).
constexpr double kErrorGrowth = 4.0;
constexpr double kErrorFloor = 1e-5;
// Region re-embedding (untangle.h, 4): regions of 1 to kReembedRings rings
// around the flipped face are tried; the input patch is the triangles
// nearest the region's vertices grown by kReembedLayers layers (at most
// kReembedMaxTriangles); up to kPlaneSweeps max-min-area sweeps in the
// plane where Tutte's map folds. Measured (2026-12-21, horse at 1,100 base
// vertices, 17 flipped faces before): rings up to 3 / 7 / 10: 16 / 8 / 8
// with the descendants following, 12 / - / 2 with them left where they are
// (then non-normal), 90.76 -> 90.36 dB; 6 layers instead of 2: the same
// folds; a region with its holes filled: 2, 90.11 dB; the input patch
// flattened with uniform weights: more folds in the plane (the region's ring
// in it was pinched). Nefertiti without the plane sweeps: 20 faces, not 1.
constexpr int kReembedRings = 10;
constexpr int kReembedLayers = 2;
constexpr std::size_t kReembedMaxTriangles = 20000;
constexpr int kPlaneSweeps = 30;

// Compressed adjacency: the items of key k are items[offsets[k] .. offsets[k+1]).
struct Adjacency {
  std::vector<std::uint32_t> offsets, items;
  std::span<const std::uint32_t> of(std::uint32_t k) const {
    return {items.data() + offsets[k], items.data() + offsets[k + 1]};
  }
};

Adjacency build_adjacency(std::size_t keys, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  Adjacency a;
  a.offsets.assign(keys + 1, 0);
  for (const auto& [k, item] : pairs) ++a.offsets[k + 1];
  for (std::size_t k = 0; k < keys; ++k) a.offsets[k + 1] += a.offsets[k];
  a.items.resize(pairs.size());
  std::vector<std::uint32_t> fill(a.offsets.begin(), a.offsets.end() - 1);
  for (const auto& [k, item] : pairs) a.items[fill[k]++] = item;
  return a;
}

class Untangler {
 public:
  Untangler(const InputSurface& input, const SemiRegularMesh& mesh, std::vector<Vec3d>& positions,
            std::vector<char>& non_normal, const UntangleOptions& options)
      : input_(input),
        mesh_(mesh),
        pos_(positions),
        non_normal_(non_normal),
        on_surface_(options.on_surface),
        reembed_(options.reembed_regions) {
    const std::size_t n = mesh.num_vertices();
    TriangleMesh extracted = mesh.extract(std::span<const Vec3d>(positions));
    // A follower on the input (on_surface) to within 1e-11 of the diagonal:
    // well inside the 1e-9 that remesh_test.cpp asks of pierced vertices.
    // (The extraction uses every vertex, so this is the remesh's box.)
    const double diag = referenced_bounding_box(extracted).diagonal();
    tolerance_ = 1e-11 * diag;
    {
      double area = 0;
      for (const Triangle& t : extracted.triangles)
        area += 0.5 * norm(cross(extracted.positions[t[1]] - extracted.positions[t[0]],
                                 extracted.positions[t[2]] - extracted.positions[t[0]]));
      if (!extracted.triangles.empty())
        error_floor_ = area / static_cast<double>(extracted.triangles.size()) * kErrorFloor * kErrorFloor * diag * diag;
    }
    triangles_ = std::move(extracted.triangles);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::uint32_t f = 0; f < triangles_.size(); ++f)
      for (std::uint32_t v : triangles_[f]) pairs.emplace_back(v, f);
    faces_of_ = build_adjacency(n, pairs);
    // Readers: the odd vertices whose prediction or frame reads a vertex.
    pairs.clear();
    Stencil stencil;
    std::vector<std::uint32_t> read;
    for (std::uint32_t w = static_cast<std::uint32_t>(mesh.num_base_vertices()); w < n; ++w) {
      const int level = mesh.birth_level(w) - 1;
      const EdgeRef e = mesh.parent_edge(w);
      butterfly_stencil(mesh, level, e, stencil);
      read.clear();
      for (const auto& [u, weight] : stencil) read.push_back(u);
      for (std::uint32_t u : mesh.corners(level, e.face)) read.push_back(u);
      if (const EdgeRef o = mesh.opposite(level, e); o.valid())
        for (std::uint32_t u : mesh.corners(level, o.face)) read.push_back(u);
      std::sort(read.begin(), read.end());
      read.erase(std::unique(read.begin(), read.end()), read.end());
      for (std::uint32_t u : read) pairs.emplace_back(u, w);
    }
    readers_ = build_adjacency(n, pairs);
    in_journal_.assign(n, 0);
    moved_.assign(n, 0);
    queued_.assign(n, 0);
    face_mark_.assign(triangles_.size(), 0);
    const std::size_t odd = n - mesh.num_base_vertices();
    for (std::size_t v = mesh.num_base_vertices(); v < n; ++v) non_normal_count_ += non_normal_[v] != 0;
    budget_ = static_cast<std::size_t>(options.max_non_normal_fraction * static_cast<double>(odd));
    initial_non_normal_ = non_normal_count_;
  }

  UntangleStats run() {
    UntangleStats stats;
    stats.flipped_before = count_all();
    if (stats.flipped_before == 0) return stats;
    for (int round = 0; round < kSingleRounds && single_moves() > 0; ++round) {
    }
    for (int pass = 0; pass < kSmoothPasses; ++pass)
      if (!smooth_clusters()) break;
    // Max-min-area moves last, on what the others left (untangle.h, 3).
    // Measured (2026-12-21, flipped faces, skull / fandisk / horse / bunny;
    // without them 61 / 47 / 56 / 19): 51 / 38 / 47 / 16, PSNR within
    // 0.01 dB. Tried first among the single moves: 43 / 35 / 43 / 16, but
    // the folded sphere of untangle_test.cpp unfolded 1.3 dB farther from the
    // sphere than it was folded. In Remesher::unfold too (new vertices,
    // within their diamonds): 46 / 45 / 51 / 16, fandisk 10.1 % non-normal.
    // Not kept either: re-embedding each cluster grown by 1-4 rings as the
    // harmonic (uniform Tutte) patch over its fixed ring, taken onto the
    // input along their mean normal: skull 61 -> 60; the patches are not
    // flat, and their projected rings not convex, so the Tutte map folds.
    for (int round = 0; round < kSingleRounds && single_moves(true) > 0; ++round) {
    }
    // Region re-embeddings last (untangle.h, 4): measured (2026-12-21)
    // horse at 1,100 base vertices 17 -> 2, nefertiti 34 -> 1, feline 2 -> 0.
    for (int round = 0; round < kSingleRounds && reembed_ && reembed_regions() > 0; ++round) {
    }
    stats.flipped_after = count_all();
    stats.non_normal_added = non_normal_count_ - initial_non_normal_;
    for (std::size_t v = 0; v < moved_.size(); ++v) {
      stats.moved_vertices += moved_[v] == 1;
      stats.followed_vertices += moved_[v] == 2;
    }
    return stats;
  }

 private:
  // Base vertices move too (bunny 19 -> 12 flipped faces, skull 101 -> 95);
  // boundary vertices are not moved (their descendants follow as the others,
  // and a boundary odd vertex that is normal, pierced along its line where
  // the boundary cut failed, follows its line like any normal vertex).
  bool movable(std::uint32_t v) const { return !mesh_.is_boundary_vertex(v); }
  bool flipped(std::uint32_t f) const {
    const Triangle& t = triangles_[f];
    std::uint32_t hint = kNoIndex;
    return input_.turned_over(pos_[t[0]], pos_[t[1]], pos_[t[2]], hint);
  }
  std::size_t count_all() const {
    std::size_t n = 0;
    for (std::uint32_t f = 0; f < triangles_.size(); ++f) n += flipped(f);
    return n;
  }
  // Calls visit(u) for the other corners of every face around v (an
  // interior neighbour twice, once per face it shares with v); returns how
  // many calls.
  template <class Visit>
  int for_each_ring_corner(std::uint32_t v, Visit visit) const {
    int count = 0;
    for (std::uint32_t f : faces_of_.of(v))
      for (std::uint32_t u : triangles_[f])
        if (u != v) {
          visit(u);
          ++count;
        }
    return count;
  }
  double ring_length(std::uint32_t v) const {
    double sum = 0;
    const int count = for_each_ring_corner(v, [&](std::uint32_t u) { sum += norm(pos_[u] - pos_[v]); });
    return count > 0 ? sum / static_cast<double>(count) : 0.0;
  }
  Vec3d ring_centroid(std::uint32_t v) const {
    Vec3d sum{};
    const int count = for_each_ring_corner(v, [&](std::uint32_t u) { sum = sum + pos_[u]; });
    return count > 0 ? sum / static_cast<double>(count) : pos_[v];
  }

  // The max-min-area point of v (kernel_point.h) in the plane through v
  // orthogonal to the input's normal at v, each face's area measured along
  // that normal (per_face false) or along the input's normal at the face's
  // centroid, as the flipped-face test does (per_face true).
  std::optional<Vec3d> kernel_point(std::uint32_t v, bool per_face) {
    std::uint32_t hint = kNoIndex;
    const Vec3d m = input_.smoothed_normal(pos_[v], hint);
    if (!(norm(m) > 0)) return std::nullopt;
    const Vec3d n = m / norm(m);
    kernel_faces_.clear();
    for (std::uint32_t f : faces_of_.of(v)) {
      const Triangle& t = triangles_[f];
      int k = 0;
      while (t[k] != v) ++k;
      Vec3d nf = n;
      if (per_face) {
        const Vec3d mf = input_.smoothed_normal((pos_[t[0]] + pos_[t[1]] + pos_[t[2]]) / 3.0, hint);
        if (norm(mf) > 0) nf = mf / norm(mf);
      }
      kernel_faces_.push_back({pos_[t[(k + 1) % 3]], pos_[t[(k + 2) % 3]], nf});
    }
    return max_min_area_point(pos_[v], n, kernel_faces_);
  }

  // ---- tentative changes: every position written goes through set(), so
  // revert() restores them and changed_faces() knows where to count.
  void set(std::uint32_t v, Vec3d p) {
    if (!in_journal_[v]) {
      journal_.push_back({v, pos_[v]});
      in_journal_[v] = 1;
    }
    pos_[v] = p;
  }
  // The descendants of v that read it, in id order (canonical: a reader is
  // born after what it reads, so it has a larger id): each normal one to the
  // point of its new line nearest where it is, and so on down.
  // (Called for every candidate of every move: the heap and the list of
  // queued vertices are members, so that a call allocates nothing.)
  void follow(std::uint32_t v) {
    auto push_readers = [&](std::uint32_t u) {
      for (std::uint32_t w : readers_.of(u))
        if (!queued_[w]) {
          queued_[w] = 1;
          heap_.push_back(w);
          std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
        }
    };
    push_readers(v);
    seen_.clear();
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      const std::uint32_t w = heap_.back();
      heap_.pop_back();
      seen_.push_back(w);
      if (non_normal_[w]) continue;  // not on a line: it keeps its position
      const int level = mesh_.birth_level(w) - 1;
      const EdgeRef e = mesh_.parent_edge(w);
      const Vec3d s = butterfly_predict(mesh_, level, e, pos_, stencil_);
      const Frame frame = local_frame(mesh_, level, e, pos_);
      Vec3d p = s + dot(pos_[w] - s, frame.n) * frame.n;
      if (on_surface_) {
        const std::optional<Vec3d> hit = input_.line_hit_near(s, frame.n, p, tolerance_);
        if (!hit || norm(*hit - p) > kMaxFollowRatio * norm(pos_[w] - s)) {
          follow_failed_ = true;  // the move is refused (see attempt())
          continue;
        }
        p = *hit;
      }
      if (p == pos_[w]) continue;
      set(w, p);
      push_readers(w);
    }
    for (std::uint32_t w : seen_) queued_[w] = 0;
  }
  void revert() {
    follow_failed_ = false;
    for (auto it = journal_.rbegin(); it != journal_.rend(); ++it) pos_[it->v] = it->old;
    clear_journal();
  }
  void clear_journal() {
    follow_failed_ = false;
    for (const Change& c : journal_) in_journal_[c.v] = 0;
    journal_.clear();
  }
  std::vector<std::uint32_t> changed_faces() {
    std::vector<std::uint32_t> faces;
    for (const Change& c : journal_)
      for (std::uint32_t f : faces_of_.of(c.v))
        if (!face_mark_[f]) {
          face_mark_[f] = 1;
          faces.push_back(f);
        }
    for (std::uint32_t f : faces) face_mark_[f] = 0;
    return faces;
  }
  // The sums of per_face(f) over `faces` without the journal's changes and
  // with them: {before, after}.
  template <class PerFace>
  std::pair<double, double> before_after(const std::vector<std::uint32_t>& faces, PerFace per_face) {
    double after = 0, before = 0;
    for (std::uint32_t f : faces) after += per_face(f);
    for (Change& c : journal_) std::swap(pos_[c.v], c.old);
    for (std::uint32_t f : faces) before += per_face(f);
    for (Change& c : journal_) std::swap(pos_[c.v], c.old);
    return {before, after};
  }
  // Flipped faces after the journal's changes minus before them, over the
  // faces they touch (the others are unchanged).
  int delta() {
    const auto [before, after] = before_after(changed_faces(), [&](std::uint32_t f) { return flipped(f) ? 1.0 : 0.0; });
    return static_cast<int>(after - before);  // counts: exact in double
  }
  // The L2 error of a face: its area times the mean squared distance from
  // the input of its edge midpoints and centroid.
  double face_error(std::uint32_t f) const {
    const Triangle& t = triangles_[f];
    const Vec3d a = pos_[t[0]], b = pos_[t[1]], c = pos_[t[2]];
    const Vec3d samples[] = {0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a), (a + b + c) / 3.0};
    double s2 = 0;
    std::uint32_t hint = kNoIndex;
    for (const Vec3d& q : samples) {
      const double d = input_.distance(q, hint);
      s2 += d * d;
    }
    return 0.5 * norm(cross(b - a, c - a)) * s2 / 4.0;
  }
  // The journal's change of the L2 error over the faces it touches (after
  // minus before), or nullopt if the error after is more than kErrorGrowth
  // times the error before plus error_floor_ per face.
  std::optional<double> error_change() {
    const std::vector<std::uint32_t> faces = changed_faces();
    const auto [before, after] = before_after(faces, [&](std::uint32_t f) { return face_error(f); });
    if (after > kErrorGrowth * before + error_floor_ * static_cast<double>(faces.size())) return std::nullopt;
    return after - before;
  }
  // Commits the journal: moved odd vertices (the `moves`) become
  // non-normal; every vertex changed is recorded once (moved_: 1 moved off
  // its line or a base vertex moved, 2 moved along its line only).
  void commit(std::span<const std::uint32_t> moves) {
    for (std::uint32_t v : moves) {
      if (v >= mesh_.num_base_vertices() && !non_normal_[v]) {
        non_normal_[v] = 1;
        ++non_normal_count_;
      }
      moved_[v] = 1;
    }
    for (const Change& c : journal_)
      if (moved_[c.v] == 0) moved_[c.v] = 2;
    clear_journal();
  }
  // Off its line within the budget: a normal odd vertex that would become
  // non-normal needs room in it (base vertices are not odd vertices).
  bool within_budget(std::uint32_t v, std::size_t pending = 0) const {
    return v < mesh_.num_base_vertices() || non_normal_[v] || non_normal_count_ + pending < budget_;
  }

  // One pass of single moves over the flipped faces; returns the moves made.
  // With `kernel`, the candidates are the max-min-area points alone.
  std::size_t single_moves(bool kernel = false) {
    std::size_t moves = 0;
    for (std::uint32_t f = 0; f < triangles_.size(); ++f) {
      if (!flipped(f)) continue;
      for (std::uint32_t v : triangles_[f]) {
        if (!movable(v) || !flipped(f)) continue;
        const Vec3d from = pos_[v];
        // The best candidate: the fewest faces turned over, then (kernel
        // moves) the smallest change of the error, within its bound.
        int best = 0;
        double best_error = 0;
        Vec3d best_point = from;
        auto attempt = [&](Vec3d p) {
          set(v, p);
          follow(v);
          const int d = follow_failed_ ? 0 : delta();
          if (!kernel) {
            if (d < best) {
              best = d;
              best_point = p;
            }
          } else if (d < 0 && d <= best) {
            if (const std::optional<double> e = error_change(); e && (d < best || *e < best_error)) {
              best = d;
              best_error = *e;
              best_point = p;
            }
          }
          revert();
        };
        // Makes the best candidate's move (v, then its followers); v leaves
        // its line unless the move was along it.
        auto keep_best = [&](bool off_line) {
          set(v, best_point);
          follow(v);
          if (off_line) {
            const std::uint32_t moved[] = {v};
            commit(moved);
          } else {
            commit({});
          }
          ++moves;
        };
        if (kernel) {
          if (!within_budget(v)) continue;
          for (const bool per_face : {false, true})
            if (const std::optional<Vec3d> k = kernel_point(v, per_face)) {
              std::uint32_t hint = kNoIndex;
              attempt(input_.closest_point(*k, hint));
              if (!on_surface_) attempt(*k);
            }
          if (best < 0) keep_best(true);
          continue;
        }
        // First along the vertex's own line (a normal vertex stays normal).
        if (!on_surface_ && v >= mesh_.num_base_vertices() && !non_normal_[v]) {
          const int level = mesh_.birth_level(v) - 1;
          const EdgeRef e = mesh_.parent_edge(v);
          const Frame frame = local_frame(mesh_, level, e, pos_);
          const double length = ring_length(v);
          for (double t : kLineSteps) {
            attempt(from + t * length * frame.n);
            attempt(from - t * length * frame.n);
          }
          if (best < 0) {
            keep_best(false);
            continue;
          }
        }
        if (!within_budget(v)) continue;
        const Vec3d centroid = ring_centroid(v);
        for (double a : kSingleMoveBlends) {
          const Vec3d target = from + a * (centroid - from);
          std::uint32_t hint = kNoIndex;
          attempt(input_.closest_point(target, hint));
          if (!on_surface_) attempt(target);
        }
        if (best == 0) {
          // Across the opposite edge (the half-turn about it, in part),
          // only where nothing nearer helped.
          Vec3d pb{}, pc{};
          for (int k = 0; k < 3; ++k)
            if (triangles_[f][k] == v) {
              pb = pos_[triangles_[f][(k + 1) % 3]];
              pc = pos_[triangles_[f][(k + 2) % 3]];
            }
          const Vec3d edge = pc - pb;
          const double len2 = dot(edge, edge);
          if (len2 > 0) {
            const Vec3d foot = pb + (dot(from - pb, edge) / len2) * edge;
            for (double a : kMirrorFractions) {
              std::uint32_t hint = kNoIndex;
              attempt(input_.closest_point(foot - a * (from - foot), hint));
            }
          }
        }
        if (best < 0) keep_best(true);
      }
    }
    return moves;
  }

  // One pass of region re-embeddings over the faces still flipped (untangle.h,
  // 4); returns the regions moved. Of a face's regions (1 to kReembedRings
  // rings), the one that turns the fewest faces over (fewer than before),
  // then adds the least error within its bound, is kept.
  std::size_t reembed_regions() {
    if (input_neighbours_.empty()) input_neighbours_ = triangle_neighbours(input_.mesh());
    std::size_t moves = 0;
    std::vector<std::uint32_t> members, best_members;
    std::vector<Vec3d> points, best_points;
    for (std::uint32_t f = 0; f < triangles_.size(); ++f) {
      if (!flipped(f)) continue;
      int best = 0;
      double best_error = 0;
      best_members.clear();
      for (int rings = 1; rings <= kReembedRings; ++rings) {
        if (!reembed(f, rings, members, points)) continue;
        for (std::size_t i = 0; i < members.size(); ++i) set(members[i], points[i]);
        const int d = delta();
        if (d < 0 && d <= best)
          if (const std::optional<double> e = error_change(); e && (d < best || *e < best_error)) {
            best = d;
            best_error = *e;
            best_members = members;
            best_points = points;
          }
        revert();
      }
      if (best_members.empty()) continue;
      for (std::size_t i = 0; i < best_members.size(); ++i) set(best_members[i], best_points[i]);
      for (std::uint32_t w : stranded(best_members)) {
        non_normal_[w] = 1;
        ++non_normal_count_;
      }
      commit(best_members);
      ++moves;
    }
    return moves;
  }

  // The normal readers of `members` (sorted) that are not members. A
  // re-embedded region moves its members alone: its readers outside keep
  // their positions and leave their lines (had they followed, the coarse
  // members' descendants, far outside the region, turned more faces over
  // than the region mended).
  std::vector<std::uint32_t> stranded(const std::vector<std::uint32_t>& members) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t v : members)
      for (std::uint32_t w : readers_.of(v))
        if (!non_normal_[w] && !std::binary_search(members.begin(), members.end(), w)) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // The re-embedding of the region around face f: its corners grown by
  // `rings` rings (all movable, and within the budget with their stranded
  // readers) are the members; they move to Tutte's embedding of the region
  // (the faces around them) inside its fixed outer ring, drawn in a flattened
  // disk of the input under it (patch_flatten.h), mended by max-min-area
  // sweeps in the plane where that folds, and taken back onto the input.
  // False if the region is no disk whose outer ring is all fixed, its input
  // patch no disk, or the embedding still folds; else `members` (id order)
  // and their new points.
  bool reembed(std::uint32_t f, int rings, std::vector<std::uint32_t>& members, std::vector<Vec3d>& points) {
    members.assign(triangles_[f].begin(), triangles_[f].end());
    std::sort(members.begin(), members.end());
    for (int r = 0; r < rings; ++r) {
      const std::size_t end = members.size();
      for (std::size_t i = 0; i < end; ++i)
        for_each_ring_corner(members[i], [&](std::uint32_t u) { members.push_back(u); });
      std::sort(members.begin(), members.end());
      members.erase(std::unique(members.begin(), members.end()), members.end());
    }
    std::size_t extra = 0;
    for (std::uint32_t v : members) {
      if (!movable(v) || !within_budget(v, extra)) return false;
      if (v >= mesh_.num_base_vertices() && !non_normal_[v]) ++extra;
    }
    if (non_normal_count_ + extra + stranded(members).size() >= budget_) return false;
    // The region: every face around a member; its vertices, members first
    // (local index i < members.size() is members[i]), then the others sorted.
    std::vector<std::uint32_t> faces;
    for (std::uint32_t v : members)
      for (std::uint32_t g : faces_of_.of(v)) faces.push_back(g);
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    const auto m = static_cast<std::ptrdiff_t>(members.size());
    std::vector<std::uint32_t> vertices = members;
    for (std::uint32_t g : faces)
      for (std::uint32_t u : triangles_[g])
        if (!std::binary_search(members.begin(), members.end(), u)) vertices.push_back(u);
    std::sort(vertices.begin() + m, vertices.end());
    vertices.erase(std::unique(vertices.begin() + m, vertices.end()), vertices.end());
    auto local = [&](std::uint32_t u) {
      const auto in_members = std::lower_bound(members.begin(), members.end(), u);
      if (in_members != members.end() && *in_members == u)
        return static_cast<std::uint32_t>(in_members - members.begin());
      return static_cast<std::uint32_t>(std::lower_bound(vertices.begin() + m, vertices.end(), u) - vertices.begin());
    };
    std::vector<Triangle> region;
    region.reserve(faces.size());
    for (std::uint32_t g : faces)
      region.push_back({local(triangles_[g][0]), local(triangles_[g][1]), local(triangles_[g][2])});
    // A disk (V - E + F = 1) whose boundary edges (one face) pass exactly
    // through the non-members, each on two of them (no pinch).
    {
      const EdgeCensus census = edge_census(region, vertices.size());
      const auto chi = static_cast<long long>(vertices.size()) - static_cast<long long>(census.edges) +
                       static_cast<long long>(region.size());
      if (chi != 1) return false;
      for (std::size_t i = 0; i < vertices.size(); ++i)
        if (census.boundary_edges_at[i] != (i < members.size() ? 0 : 2)) return false;
    }
    // The input under the region: the triangles nearest its vertices, grown.
    std::vector<std::uint32_t> nearest(vertices.size());
    std::vector<Vec3d> foot(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      std::uint32_t hint = kNoIndex;
      foot[i] = input_.closest_point(pos_[vertices[i]], hint);
      nearest[i] = input_.triangle(hint);
      if (nearest[i] == InputSurface::kNoTriangle) return false;
    }
    const std::optional<InputPatch> patch =
        InputPatch::grow(input_.mesh(), input_neighbours_, nearest, kReembedLayers, kReembedMaxTriangles);
    if (!patch) return false;
    std::vector<std::optional<PlanePoint>> fixed(vertices.size());
    for (std::size_t i = members.size(); i < vertices.size(); ++i)
      if (!(fixed[i] = patch->to_plane(nearest[i], foot[i]))) return false;
    std::optional<std::vector<PlanePoint>> plane = tutte_embedding(vertices.size(), region, fixed);
    if (!plane) return false;
    std::vector<PlanePoint>& uv = *plane;
    auto folded = [&] {
      for (const Triangle& t : region)
        if (!(orient2(uv[t[0]], uv[t[1]], uv[t[2]]) > 0)) return true;
      return false;
    };
    // Where the fixed ring is not convex Tutte's map may fold: each member
    // to its max-min-area point in the plane (kernel_point.h; exact there),
    // if that raises the smallest area of its faces.
    if (folded()) {
      std::vector<std::vector<std::uint32_t>> around(members.size());
      for (std::uint32_t g = 0; g < region.size(); ++g)
        for (std::uint32_t u : region[g])
          if (u < members.size()) around[u].push_back(g);
      const Vec3d up{0, 0, 1};
      auto lift = [](PlanePoint q) { return Vec3d{q.u, q.v, 0}; };
      std::vector<KernelFace> ring;
      for (int sweep = 0; sweep < kPlaneSweeps && folded(); ++sweep)
        for (std::uint32_t i = 0; i < members.size(); ++i) {
          ring.clear();
          double smallest = std::numeric_limits<double>::infinity();
          for (std::uint32_t g : around[i]) {
            const Triangle& t = region[g];
            int k = 0;
            while (t[k] != i) ++k;
            const PlanePoint a = uv[t[(k + 1) % 3]], b = uv[t[(k + 2) % 3]];
            ring.push_back({lift(a), lift(b), up});
            smallest = std::min(smallest, 0.5 * orient2(uv[i], a, b));
          }
          double area = 0;
          if (const std::optional<Vec3d> q = max_min_area_point(lift(uv[i]), up, ring, &area); q && area > smallest)
            uv[i] = {q->x, q->y};
        }
      if (folded()) return false;
    }
    points.resize(members.size());
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::optional<Vec3d> p = patch->to_surface(uv[i]);
      if (!p) return false;
      points[i] = *p;
    }
    return true;
  }

  // One pass of cluster smoothing; false when no face is flipped.
  bool smooth_clusters() {
    const std::size_t n = mesh_.num_vertices();
    std::vector<char> in_region(n, 0);
    bool any = false;
    for (std::uint32_t f = 0; f < triangles_.size(); ++f)
      if (flipped(f)) {
        any = true;
        for (std::uint32_t v : triangles_[f]) in_region[v] = 1;
      }
    if (!any) return false;
    std::vector<char> grown = in_region;
    for (int ring = 0; ring < kGrowRings; ++ring) {
      in_region = grown;
      for (std::uint32_t v = 0; v < n; ++v)
        if (in_region[v])
          for (std::uint32_t f : faces_of_.of(v))
            for (std::uint32_t u : triangles_[f]) grown[u] = 1;
    }
    // Connected clusters of the grown region, each in id order.
    std::vector<std::uint32_t> cluster_of(n, kNoIndex);
    std::vector<std::vector<std::uint32_t>> clusters;
    for (std::uint32_t v = 0; v < n; ++v) {
      if (!grown[v] || cluster_of[v] != kNoIndex) continue;
      const auto id = static_cast<std::uint32_t>(clusters.size());
      clusters.emplace_back();
      std::vector<std::uint32_t> stack{v};
      cluster_of[v] = id;
      while (!stack.empty()) {
        const std::uint32_t u = stack.back();
        stack.pop_back();
        clusters.back().push_back(u);
        for (std::uint32_t f : faces_of_.of(u))
          for (std::uint32_t w : triangles_[f])
            if (grown[w] && cluster_of[w] == kNoIndex) {
              cluster_of[w] = id;
              stack.push_back(w);
            }
      }
      std::sort(clusters.back().begin(), clusters.back().end());
    }
    for (const std::vector<std::uint32_t>& cluster : clusters) smooth_cluster(cluster);
    return true;
  }

  // Up to kSmoothIterations Jacobi steps of the cluster's movable vertices;
  // the step count with the fewest flipped faces is kept if it has fewer
  // than before.
  void smooth_cluster(const std::vector<std::uint32_t>& cluster) {
    std::vector<std::uint32_t> members;
    std::size_t extra = 0;  // normal members that would become non-normal
    for (std::uint32_t v : cluster) {
      if (!movable(v) || !within_budget(v, extra)) continue;
      if (v >= mesh_.num_base_vertices() && !non_normal_[v]) ++extra;
      members.push_back(v);
    }
    if (members.empty()) return;
    std::vector<Vec3d> targets(members.size());
    auto step = [&] {
      for (std::size_t i = 0; i < members.size(); ++i) {
        std::uint32_t hint = kNoIndex;
        targets[i] = input_.closest_point(0.5 * (pos_[members[i]] + ring_centroid(members[i])), hint);
      }
      for (std::size_t i = 0; i < members.size(); ++i) {
        set(members[i], targets[i]);
        follow(members[i]);
      }
    };
    int best = 0, best_steps = 0;
    for (int k = 1; k <= kSmoothIterations; ++k) {
      step();
      if (follow_failed_) break;  // this step and any later one are refused
      const int d = delta();
      if (d < best) {
        best = d;
        best_steps = k;
      }
    }
    revert();
    if (best_steps == 0) return;
    for (int k = 0; k < best_steps; ++k) step();
    commit(members);
  }

  struct Change {
    std::uint32_t v;
    Vec3d old;
  };
  const InputSurface& input_;
  const SemiRegularMesh& mesh_;
  std::vector<Vec3d>& pos_;
  std::vector<char>& non_normal_;
  std::vector<Triangle> triangles_;
  Adjacency faces_of_, readers_;
  std::vector<Change> journal_;
  std::vector<char> in_journal_, queued_, face_mark_;
  Stencil stencil_;
  std::vector<std::uint32_t> heap_, seen_;  // follow()'s min-heap of vertex ids and what it popped
  std::size_t non_normal_count_ = 0, initial_non_normal_ = 0, budget_ = 0;
  std::vector<std::uint8_t> moved_;  // per vertex, see commit()
  const bool on_surface_;
  const bool reembed_;  // stage 4 (UntangleOptions::reembed_regions)
  double tolerance_ = 0;
  bool follow_failed_ = false;            // a descendant could not follow (on_surface_) since the last revert or commit
  double error_floor_ = 0;                // per face, see error_change()
  std::vector<KernelFace> kernel_faces_;  // kernel_point()'s scratch
  std::vector<std::array<std::uint32_t, 3>> input_neighbours_;  // of the input's triangles, built on first use
};

}  // namespace

UntangleStats untangle_flipped_faces(const InputSurface& input, const SemiRegularMesh& mesh,
                                     std::vector<Vec3d>& positions, std::vector<char>& non_normal,
                                     const UntangleOptions& options) {
  Untangler untangler(input, mesh, positions, non_normal, options);
  return untangler.run();
}

}  // namespace nmc
