// distance.cpp — nearest-triangle queries (Embree 3 BVH + exact double
// distance in the point-query callback) and one-sided METRO statistics.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998).
//
// Why Embree's point query and not a BVH of our own: Embree builds a 100K-face
// BVH in a few milliseconds and its traversal is SIMD; all we add is the
// callback, which measures each candidate triangle exactly in double and
// shrinks the query radius. The radius Embree sees is a float, so it is
// rounded up and inflated by kRadiusMargin (see distance.h): a box is culled
// only when it is provably farther than the best distance found so far.
#include "metric/distance.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <exception>
#include <limits>
#include <new>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "metric/point_triangle.h"

namespace nmc::detail {

namespace {

// A triangle's corners stored together (one or two cache lines instead of an
// index load and three scattered position loads per candidate), and its unit
// normal for the plane-distance rejection test. The normal is left zero,
// which disables the test, for slivers (|ab × ac| < 1e-3·|ab|·|ac|): their
// rounded normal direction is too uncertain for the bound to be safe.
struct PackedTriangle {
  Vec3d a, b, c, unit_normal;
};

// 10 bits per axis of a coordinate in [-1, 1], spread to every third bit.
std::uint32_t spread_bits(double x) {
  const double clamped = std::clamp((x + 1) * 512.0, 0.0, 1023.0);
  std::uint32_t v = static_cast<std::uint32_t>(clamped);
  v = (v | (v << 16)) & 0x030000FFu;
  v = (v | (v << 8)) & 0x0300F00Fu;
  v = (v | (v << 4)) & 0x030C30C3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

std::uint32_t morton_code(Vec3d p) { return spread_bits(p.x) | (spread_bits(p.y) << 1) | (spread_bits(p.z) << 2); }

}  // namespace

struct NearestTriangleQuery::Impl {
  std::vector<PackedTriangle> packed;
  std::vector<std::uint32_t> order;  // packed index -> the mesh's triangle index
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

// The state of one query, reached from the callback through userPtr.
struct QueryState {
  const PackedTriangle* triangles;
  Vec3d p;
  double best_d2;
  double reject_above;  // a plane distance beyond this cannot beat best_d2
  std::uint32_t best_triangle;
};

// The distance to a triangle's plane never exceeds the distance to the
// triangle, so a triangle whose plane is farther than the best distance so
// far is skipped without the region walk. The test must be conservative to
// the rounding: skipping a triangle that the walk would have measured a hair
// below the best would make the answer depend on the visiting order (and so
// on the hint, i.e. on the thread schedule). In the scaled frame (|coord| ≤ 1,
// so |p − a| ≤ 4 for the facade's queries), with the sliver cut-off above,
// the rounded unit normal is within ~5e-13 rad of the true one and the plane
// distance within ~2e-12 of the true one; the slack, 1e-9 absolute plus 1e-9
// relative, is far above that and far below any distance worth measuring.
double rejection_bound(double best_d2) { return std::sqrt(best_d2) * (1 + 1e-9) + 1e-9; }

// The float radius for a best squared distance: rounded up, then inflated.
float search_radius(double best_d2) {
  const double r = std::sqrt(best_d2) + NearestTriangleQuery::kRadiusMargin;
  float rf = static_cast<float>(r);
  if (static_cast<double>(rf) < r) rf = std::nextafter(rf, std::numeric_limits<float>::infinity());
  return rf;
}

bool point_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<QueryState*>(args->userPtr);
  const PackedTriangle& t = state->triangles[args->primID];
  if (std::fabs(dot(state->p - t.a, t.unit_normal)) > state->reject_above) return false;
  const double d2 = point_triangle_squared_distance(state->p, t.a, t.b, t.c);
  if (d2 < state->best_d2) {
    state->best_d2 = d2;
    state->reject_above = rejection_bound(d2);
    state->best_triangle = args->primID;
    args->query->radius = search_radius(d2);
    return true;  // the radius shrank
  }
  return false;
}

Status embree_status(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error == RTC_ERROR_NONE) return ok_status();
  if (error == RTC_ERROR_OUT_OF_MEMORY) return resource_limit(std::string("metric: embree out of memory in ") + what);
  return invalid_mesh(std::string("metric: embree error ") + std::to_string(static_cast<int>(error)) + " in " + what);
}

}  // namespace

NearestTriangleQuery::NearestTriangleQuery(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NearestTriangleQuery::~NearestTriangleQuery() = default;

Result<std::unique_ptr<NearestTriangleQuery>> NearestTriangleQuery::build(const TriangleMesh& mesh, unsigned threads) {
  auto impl = std::make_unique<Impl>();
  const std::string config = "threads=" + std::to_string(std::max(1u, threads));
  impl->device = rtcNewDevice(config.c_str());
  if (!impl->device) return embree_status(nullptr, "rtcNewDevice");

  RTCGeometry geometry = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (!geometry) return embree_status(impl->device, "rtcNewGeometry");
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.positions.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    return embree_status(impl->device, "rtcSetNewGeometryBuffer");
  }
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    // Round to nearest: the margin accounts for the 2^-24 this loses.
    vertices[3 * v + 0] = static_cast<float>(mesh.positions[v].x);
    vertices[3 * v + 1] = static_cast<float>(mesh.positions[v].y);
    vertices[3 * v + 2] = static_cast<float>(mesh.positions[v].z);
  }
  impl->packed.reserve(mesh.triangles.size());
  std::vector<std::uint32_t> order(mesh.triangles.size());
  {
    // Triangles in Morton order of their centroids: a BVH leaf then refers
    // to neighbouring PackedTriangles, and the Morton-ordered queries walk
    // memory mostly forward (~15% faster on venus than the file's order).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keys;
    for (std::size_t f = 0; f < order.size(); ++f) {
      const Triangle& t = mesh.triangles[f];
      const Vec3d centroid = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
      keys.emplace_back(morton_code(centroid), static_cast<std::uint32_t>(f));
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t f = 0; f < order.size(); ++f) order[f] = keys[f].second;
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[order[f]];
    for (std::size_t k = 0; k < 3; ++k) indices[3 * f + k] = t[k];
    PackedTriangle p{mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]], {}};
    const Vec3d n = cross(p.b - p.a, p.c - p.a);
    const double len = norm(n);
    if (len > 0 && len >= 1e-3 * norm(p.b - p.a) * norm(p.c - p.a)) p.unit_normal = n / len;
    impl->packed.push_back(p);
  }
  impl->order = std::move(order);
  rtcCommitGeometry(geometry);
  impl->scene = rtcNewScene(impl->device);
  if (!impl->scene) {
    rtcReleaseGeometry(geometry);
    return embree_status(impl->device, "rtcNewScene");
  }
  rtcAttachGeometry(impl->scene, geometry);
  rtcReleaseGeometry(geometry);  // the scene holds the reference now
  rtcCommitScene(impl->scene);
  NMC_RETURN_IF_ERROR(embree_status(impl->device, "rtcCommitScene"));
  return std::unique_ptr<NearestTriangleQuery>(new NearestTriangleQuery(std::move(impl)));
}

double NearestTriangleQuery::squared_distance(Vec3d p, std::uint32_t& hint) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  QueryState state{impl_->packed.data(), p, kInf, kInf, 0};
  if (hint < impl_->packed.size()) {
    const PackedTriangle& t = impl_->packed[hint];
    state.best_d2 = point_triangle_squared_distance(p, t.a, t.b, t.c);
    state.reject_above = rejection_bound(state.best_d2);
    state.best_triangle = hint;
  }
  RTCPointQuery query;
  query.x = static_cast<float>(p.x);
  query.y = static_cast<float>(p.y);
  query.z = static_cast<float>(p.z);
  query.time = 0.0f;
  query.radius = std::isfinite(state.best_d2) ? search_radius(state.best_d2) : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, point_query_callback, &state);
  hint = state.best_triangle;
  return state.best_d2;
}

std::uint32_t NearestTriangleQuery::mesh_triangle(std::uint32_t hint) const {
  return hint < impl_->order.size() ? impl_->order[hint] : kNoTriangle;
}

Vec3d NearestTriangleQuery::closest_point(Vec3d p, std::uint32_t& hint) const {
  if (!std::isfinite(squared_distance(p, hint)) || hint >= impl_->packed.size()) return p;  // an empty mesh
  const PackedTriangle& t = impl_->packed[hint];
  return closest_point_on_triangle(p, t.a, t.b, t.c).closest;
}

namespace {

// A triangle as its three corners in lexicographic order: equal keys mean
// the same point set, whatever the indices and orientation.
struct CornerKey {
  std::array<Vec3d, 3> corners;
  bool operator==(const CornerKey&) const = default;
};

bool lex_less(const Vec3d& a, const Vec3d& b) { return a.x != b.x ? a.x < b.x : (a.y != b.y ? a.y < b.y : a.z < b.z); }

CornerKey corner_key(const TriangleMesh& mesh, const Triangle& t) {
  CornerKey key{{mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]}};
  // +0.0 turns -0.0 into +0.0, so that equal coordinates hash equally.
  for (Vec3d& c : key.corners) c += Vec3d{0.0, 0.0, 0.0};
  std::sort(key.corners.begin(), key.corners.end(), lex_less);
  return key;
}

struct CornerKeyHash {
  std::uint64_t operator()(const CornerKey& key) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (const Vec3d& c : key.corners) {
      for (int k = 0; k < 3; ++k) {
        h ^= std::bit_cast<std::uint64_t>(c[k]) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      }
    }
    return h;
  }
};

struct ChunkStats {
  double sum = 0, sum_sq = 0, max = 0;
};

// Puts a chunk's samples in Morton order (ties by position in the chunk, so
// the order is a function of the chunk alone). Random face samples are
// scattered over the surface; in this order consecutive samples are near
// each other, and the nearest triangle of one, tried first for the next,
// gives the BVH search a tight starting radius.
void sort_spatially(std::vector<SurfaceSample>& samples, std::vector<std::pair<std::uint32_t, std::uint32_t>>& keys,
                    std::vector<SurfaceSample>& scratch) {
  keys.clear();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    keys.emplace_back(morton_code(samples[i].p), static_cast<std::uint32_t>(i));
  }
  std::sort(keys.begin(), keys.end());
  scratch.clear();
  for (const auto& k : keys) scratch.push_back(samples[k.second]);
  samples.swap(scratch);
}

}  // namespace

std::vector<std::uint8_t> faces_shared_with(const TriangleMesh& from, const TriangleMesh& to) {
  // A sorted array of (hash, face) pairs instead of a hash set of keys: one
  // allocation instead of one per face (the set was a fifth of a metric run
  // on a 400K-face decoding). Equal hashes are confirmed on the corners, so
  // a collision never marks a face; ties sort by face, so the result cannot
  // depend on the sort.
  const CornerKeyHash hash;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> target(to.triangles.size());
  for (std::size_t f = 0; f < to.triangles.size(); ++f)
    target[f] = {hash(corner_key(to, to.triangles[f])), static_cast<std::uint32_t>(f)};
  std::sort(target.begin(), target.end());
  std::vector<std::uint8_t> shared(from.triangles.size(), 0);
  for (std::size_t f = 0; f < from.triangles.size(); ++f) {
    const CornerKey key = corner_key(from, from.triangles[f]);
    const std::uint64_t h = hash(key);
    auto it = std::lower_bound(target.begin(), target.end(), std::pair{h, std::uint32_t{0}});
    for (; it != target.end() && it->first == h; ++it) {
      if (corner_key(to, to.triangles[it->second]) == key) {
        shared[f] = 1;
        break;
      }
    }
  }
  return shared;
}

Result<OneSidedError> one_sided_distance(const TriangleMesh& from, const TriangleMesh& to,
                                         std::size_t requested_samples, std::uint64_t seed, unsigned threads,
                                         double unscale) {
  NMC_ASSIGN_OR_RETURN(auto query, NearestTriangleQuery::build(to, threads));
  const SurfaceSampler sampler(from);
  const std::vector<std::uint8_t> shared = faces_shared_with(from, to);
  const std::size_t total = sampler.sample_count(requested_samples);
  const std::size_t chunks = (total + kSampleChunk - 1) / kSampleChunk;
  std::vector<ChunkStats> stats(chunks);
  std::atomic<std::size_t> next_chunk{0};
  std::atomic<bool> failed{false};

  // Each worker takes the next chunk until none is left; which worker does
  // which chunk varies from run to run, the per-chunk figures do not.
  auto worker = [&]() noexcept {
    try {
      std::vector<SurfaceSample> samples, scratch;
      std::vector<std::pair<std::uint32_t, std::uint32_t>> keys;
      samples.reserve(kSampleChunk);
      scratch.reserve(kSampleChunk);
      keys.reserve(kSampleChunk);
      std::uint32_t hint = std::numeric_limits<std::uint32_t>::max();
      for (;;) {
        const std::size_t chunk = next_chunk.fetch_add(1);
        if (chunk >= chunks || failed.load()) return;
        samples.clear();
        sampler.generate_chunk(seed, chunk, total, samples);
        sort_spatially(samples, keys, scratch);
        ChunkStats s;
        for (const SurfaceSample& sample : samples) {
          if (sample.face != SurfaceSample::kVertexSample && shared[sample.face]) continue;  // exactly 0
          const double d2 = query->squared_distance(sample.p, hint);
          const double d = std::sqrt(d2);
          s.max = std::max(s.max, d);
          // The mean and the RMS estimate surface integrals: only the
          // area-uniform points are unbiased samples of them. The vertices
          // (a set of zero area, where a remesh through them has distance
          // 0 and an input's creases are farthest from a remesh) bias the
          // estimate by their share of the samples; they serve the maximum.
          if (sample.face == SurfaceSample::kVertexSample) continue;
          s.sum += d;
          s.sum_sq += d2;
        }
        stats[chunk] = s;
      }
    } catch (...) {
      failed.store(true);  // only bad_alloc is possible here
    }
  };
  const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), chunks));
  std::vector<std::thread> pool;
  try {
    pool.reserve(workers - 1);
    for (unsigned i = 1; i < workers; ++i) pool.emplace_back(worker);
  } catch (...) {
    // Could not start every thread: the ones running and this one finish the job.
  }
  worker();
  for (std::thread& t : pool) t.join();
  if (failed.load()) return resource_limit("metric: out of memory while sampling");

  ChunkStats all;
  for (const ChunkStats& s : stats) {
    all.sum += s.sum;
    all.sum_sq += s.sum_sq;
    all.max = std::max(all.max, s.max);
  }
  OneSidedError e;
  e.samples = total;
  const double n = static_cast<double>(total - sampler.vertex_count());  // face points, >= 1
  e.mean = all.sum / n * unscale;
  e.rms = std::sqrt(all.sum_sq / n) * unscale;
  e.max = all.max * unscale;
  return e;
}

}  // namespace nmc::detail
