// Codec speed and decoder memory on a ~100K-vertex hierarchy: a 192-face
// torus refined 5 levels (98K vertices), odd vertices projected to the
// smooth torus (realistic, mostly normal details).
// - BM_Encode: encode() as a whole; BM_ForwardTransform: its wavelet
//   analysis; coding alone = the difference (coefficients/s counters).
// - BM_Decode: decode() of the whole stream (zerotree + inverse transform +
//   extraction, no flatness pass): output vertices/s, and the peak heap
//   bytes per output vertex (the C allocator interposed, below).
// - BM_DecodeDense: the same on a bumpy torus whose every coefficient is
//   significant, so that the output is the whole ~100K-vertex hierarchy.
#include <benchmark/benchmark.h>

#include <malloc.h>
#include <sys/resource.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>

#include "mesh/nrm_format.h"
#include "nmc/codec.h"
#include "nmc/generate.h"
#include "wavelet/wavelet.h"

namespace {
// Live heap bytes and their peak. Signed: blocks allocated before tracking
// began (or by an aligned allocator, not interposed) may be freed here; the
// benchmark only reads the peak relative to the level at its start.
std::atomic<std::int64_t> g_heap{0}, g_peak{0};
void note_alloc(void* p) {
  if (p == nullptr) return;
  const auto size = static_cast<std::int64_t>(malloc_usable_size(p));
  const std::int64_t now = g_heap.fetch_add(size) + size;
  std::int64_t peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
}
void note_free(void* p) {
  if (p != nullptr) g_heap.fetch_sub(static_cast<std::int64_t>(malloc_usable_size(p)));
}
}  // namespace

// The C allocator is interposed, not operator new: the decoder grows its
// largest arrays with realloc (core/pod_vector.h), and operator new calls
// malloc, so this sees every allocation of both kinds. glibc exports its
// implementations as __libc_*.
extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void __libc_free(void*) noexcept;

void* malloc(std::size_t size) noexcept {
  void* p = __libc_malloc(size);
  note_alloc(p);
  return p;
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  void* p = __libc_calloc(n, size);
  note_alloc(p);
  return p;
}
void* realloc(void* old, std::size_t size) noexcept {
  note_free(old);
  void* p = __libc_realloc(old, size);
  // A failed realloc leaves the old block allocated.
  note_alloc(p != nullptr || size == 0 ? p : old);
  return p;
}
void free(void* p) noexcept {
  note_free(p);
  __libc_free(p);
}
}

namespace nmc {
namespace {

struct Fixture {
  SemiRegularSurface surface;
  EncodedStream stream;
};

// dense = false: the smooth torus (most fine details quantize to zero, so
// the decoder builds about a quarter of the hierarchy). dense = true: the
// same torus with a bumpy surface (radius modulated by a product of sines),
// so that every coefficient is significant and the decoded mesh is the whole
// ~100K-vertex hierarchy.
Fixture& fixture(bool dense = false) {
  static std::unique_ptr<Fixture> fixtures[2];
  std::unique_ptr<Fixture>& f = fixtures[dense ? 1 : 0];
  if (!f) {
    f = std::make_unique<Fixture>();
    const TriangleMesh base = make_torus(16, 6);
    f->surface.mesh = SemiRegularMesh::from_base(base).value();
    f->surface.mesh.split_uniformly(5);
    f->surface.mesh.canonicalize();
    WaveletCoefficients zero;
    zero.scale = base.positions;
    zero.details.assign(f->surface.mesh.num_vertices() - f->surface.mesh.num_base_vertices(), Vec3d{});
    f->surface.positions = inverse_transform(f->surface.mesh, zero, WaveletTransform::Butterfly);
    for (std::size_t v = f->surface.mesh.num_base_vertices(); v < f->surface.positions.size(); ++v) {
      Vec3d& p = f->surface.positions[v];
      const Vec3d centre = Vec3d{p.x, p.y, 0} / norm(Vec3d{p.x, p.y, 0});
      const Vec3d d = p - centre;
      // Angles around the axis and around the tube.
      const double theta = std::atan2(p.y, p.x), phi = std::atan2(d.z, dot(d, centre));
      const double bumps = dense ? 1.0 + 0.08 * std::sin(40.0 * theta) * std::sin(12.0 * phi) : 1.0;
      p = centre + 0.35 * bumps * d / norm(d);
    }
    f->surface.source_vertices = f->surface.mesh.num_vertices();
    f->stream = encode(f->surface, {}).value();
  }
  return *f;
}

void BM_Encode(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(encode(f.surface, {}));
  state.counters["coefficients"] = static_cast<double>(f.stream.coefficients);
  state.counters["coeff/s"] =
      benchmark::Counter(static_cast<double>(f.stream.coefficients), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes"] = static_cast<double>(f.stream.bytes.size());
}
BENCHMARK(BM_Encode)->Unit(benchmark::kMillisecond);

void BM_ForwardTransform(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(forward_transform(f.surface.mesh, f.surface.positions, WaveletTransform::Butterfly));
}
BENCHMARK(BM_ForwardTransform)->Unit(benchmark::kMillisecond);

// Decodes the whole stream of a fixture: output vertices/s and peak heap
// bytes per output vertex.
void run_decode(benchmark::State& state, bool dense, bool flatness = false) {
  Fixture& f = fixture(dense);
  DecodeOptions options;
  if (!flatness) options.flatness = 0;
  std::size_t vertices = 0;
  double peak_per_vertex = 0;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const long faults_before = usage.ru_minflt + usage.ru_majflt;
  for (auto _ : state) {
    const std::int64_t before = g_heap.load();
    g_peak.store(before);
    Result<DecodedMesh> mesh = decode(f.stream.bytes, options);
    if (!mesh.ok()) {
      state.SkipWithError(mesh.status().message().c_str());
      return;
    }
    vertices = mesh->mesh.positions.size();
    peak_per_vertex = static_cast<double>(g_peak.load() - before) / static_cast<double>(vertices);
    benchmark::DoNotOptimize(mesh);
  }
  // Page faults per decode: first touches of memory the allocator had given
  // back to the system, a large part of the time on a virtual machine.
  getrusage(RUSAGE_SELF, &usage);
  state.counters["faults"] =
      static_cast<double>(usage.ru_minflt + usage.ru_majflt - faults_before) / static_cast<double>(state.iterations());
  if (dense) state.counters["bytes"] = static_cast<double>(f.stream.bytes.size());
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["vertices/s"] =
      benchmark::Counter(static_cast<double>(vertices), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_B_per_vertex"] = peak_per_vertex;
}

void BM_Decode(benchmark::State& state) { run_decode(state, false); }
BENCHMARK(BM_Decode)->Unit(benchmark::kMillisecond);

void BM_DecodeDense(benchmark::State& state) { run_decode(state, true); }
BENCHMARK(BM_DecodeDense)->Unit(benchmark::kMillisecond);

// The same streams with the decoder's default flatness pass (what `nmc
// decode` does): more output vertices, made without coefficients.
void BM_DecodeDefaultFlatness(benchmark::State& state) { run_decode(state, false, true); }
BENCHMARK(BM_DecodeDefaultFlatness)->Unit(benchmark::kMillisecond);
void BM_DecodeDenseDefaultFlatness(benchmark::State& state) { run_decode(state, true, true); }
BENCHMARK(BM_DecodeDenseDefaultFlatness)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nmc

BENCHMARK_MAIN();
