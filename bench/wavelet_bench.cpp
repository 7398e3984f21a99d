// Wavelet transform speed: forward and inverse of both transforms on a
// 5-level uniform hierarchy over a 192-face base (98K vertices), and the
// hierarchy's memory per finest-level vertex at 1M vertices.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "mesh/semi_regular_mesh.h"
#include "nmc/generate.h"
#include "wavelet/wavelet.h"

namespace nmc {
namespace {

struct Fixture {
  TriangleMesh base;
  SemiRegularMesh mesh;
  std::vector<Vec3d> positions;
};

// A torus of 192 faces refined `levels` times; odd vertices on the smooth
// torus (so details are realistic, not zero).
Fixture& fixture(int levels) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[levels];
  if (!slot) {
    slot = std::make_unique<Fixture>(
        Fixture{make_torus(16, 6), SemiRegularMesh::from_base(make_torus(16, 6)).value(), {}});
    slot->mesh.split_uniformly(levels);
    slot->mesh.canonicalize();
    WaveletCoefficients zero;
    zero.scale = slot->base.positions;
    zero.details.assign(slot->mesh.num_vertices() - slot->mesh.num_base_vertices(), Vec3d{});
    slot->positions = inverse_transform(slot->mesh, zero, WaveletTransform::Butterfly);
    for (std::size_t v = slot->mesh.num_base_vertices(); v < slot->positions.size(); ++v) {
      Vec3d& p = slot->positions[v];  // project to the smooth torus R = 1, r = 0.35
      Vec3d ring{p.x, p.y, 0};
      Vec3d centre = ring / norm(ring);
      Vec3d d = p - centre;
      p = centre + 0.35 * d / norm(d);
    }
  }
  return *slot;
}

void run_forward(benchmark::State& state, WaveletTransform t) {
  Fixture& f = fixture(5);
  for (auto _ : state) benchmark::DoNotOptimize(forward_transform(f.mesh, f.positions, t));
  state.counters["vertices"] = static_cast<double>(f.mesh.num_vertices());
  state.counters["vertices/s"] =
      benchmark::Counter(static_cast<double>(f.mesh.num_vertices()), benchmark::Counter::kIsIterationInvariantRate);
}
void run_inverse(benchmark::State& state, WaveletTransform t) {
  Fixture& f = fixture(5);
  WaveletCoefficients c = forward_transform(f.mesh, f.positions, t).value();
  for (auto _ : state) benchmark::DoNotOptimize(inverse_transform(f.mesh, c, t));
  state.counters["vertices"] = static_cast<double>(f.mesh.num_vertices());
  state.counters["vertices/s"] =
      benchmark::Counter(static_cast<double>(f.mesh.num_vertices()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ButterflyForward(benchmark::State& s) { run_forward(s, WaveletTransform::Butterfly); }
void BM_ButterflyInverse(benchmark::State& s) { run_inverse(s, WaveletTransform::Butterfly); }
void BM_LoopForward(benchmark::State& s) { run_forward(s, WaveletTransform::Loop); }
void BM_LoopInverse(benchmark::State& s) { run_inverse(s, WaveletTransform::Loop); }
BENCHMARK(BM_ButterflyForward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ButterflyInverse)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoopForward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoopInverse)->Unit(benchmark::kMillisecond);

// Memory of a ~1M-vertex hierarchy (a 512-face torus at 6 levels: 2.1M
// finest faces, 1.05M vertices): bytes per vertex, positions (24 B) included.
void BM_HierarchyMemory(benchmark::State& state) {
  const int levels = static_cast<int>(state.range(0));
  std::size_t bytes = 0, vertices = 0;
  for (auto _ : state) {
    SemiRegularMesh mesh = SemiRegularMesh::from_base(make_torus(32, 8)).value();
    mesh.split_uniformly(levels);
    mesh.canonicalize();
    bytes = mesh.memory_bytes() + mesh.num_vertices() * sizeof(Vec3d);
    vertices = mesh.num_vertices();
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["bytes_per_vertex"] = static_cast<double>(bytes) / static_cast<double>(vertices);
}
BENCHMARK(BM_HierarchyMemory)->Arg(6)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nmc

BENCHMARK_MAIN();
