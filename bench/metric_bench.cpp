// metric_bench — speed of the METRO metric: 1M samples of one surface against
// a 100K-face mesh (venus.off from ../shared when present, else a generated
// icosphere(6), 81,920 faces), one direction and both, all cores and one.
//
// The sampled surface is the target with every vertex moved by a uniform
// random offset in [−ε, ε]³, ε = 1e-3·diag (what a lossy codec does), so the
// queries are realistic: near, but not on, the target. Each run also checks
// the answer: every point of a moved face is within √3·ε of its original,
// so max ≤ √3·ε, and the RMS must be a sizeable fraction of ε.
//
// Run: build-metric-rel/bin/metric_bench --benchmark_filter=OneSided
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "nmc/generate.h"
#include "nmc/io.h"
#include "nmc/metric.h"

namespace {

struct Fixture {
  nmc::TriangleMesh target, moved;
  double epsilon = 0;
  std::string name;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    const std::string venus = std::string(NMC_SHARED_DIR) + "/data/meshes/venus.off";
    nmc::Result<nmc::TriangleMesh> mesh =
        std::filesystem::exists(venus) ? nmc::read_mesh(venus) : nmc::Result<nmc::TriangleMesh>(nmc::make_icosphere(6));
    if (!mesh.ok()) {
      std::fprintf(stderr, "metric_bench: %s\n", mesh.status().message().c_str());
      std::exit(1);
    }
    x.name = std::filesystem::exists(venus) ? "venus.off" : "icosphere(6)";
    x.target = std::move(mesh).value();
    const double diag = nmc::referenced_bounding_box(x.target).diagonal();
    x.epsilon = 1e-3 * diag;
    x.moved = x.target;
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(-x.epsilon, x.epsilon);
    for (nmc::Vec3d& p : x.moved.positions) p += nmc::Vec3d{u(rng), u(rng), u(rng)};
    std::printf("metric_bench: %s, %zu vertices, %zu faces, eps = %.3g\n", x.name.c_str(), x.target.positions.size(),
                x.target.triangles.size(), x.epsilon);
    return x;
  }();
  return f;
}

bool plausible(benchmark::State& state, const nmc::OneSidedError& e, double epsilon) {
  if (e.max > std::sqrt(3.0) * epsilon * (1 + 1e-9) || e.rms < 0.1 * epsilon) {
    state.SkipWithError("implausible distances");
    return false;
  }
  return true;
}

void BM_OneSided1M(benchmark::State& state) {
  const Fixture& f = fixture();
  nmc::MetricOptions options;
  options.samples = 1'000'000;
  options.threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    nmc::Result<nmc::OneSidedError> e = nmc::measure_one_sided(f.moved, f.target, options);
    if (!e.ok()) {
      state.SkipWithError(e.status().message().c_str());
      return;
    }
    if (!plausible(state, *e, f.epsilon)) return;
    benchmark::DoNotOptimize(e->rms);
    state.counters["rms_over_eps"] = e->rms / f.epsilon;
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(options.samples), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(f.name);
}
// Argument: threads (0 = all cores).
BENCHMARK(BM_OneSided1M)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_Symmetric1M(benchmark::State& state) {
  const Fixture& f = fixture();
  nmc::MetricOptions options;
  options.samples = 1'000'000;
  for (auto _ : state) {
    nmc::Result<nmc::ErrorReport> r = nmc::measure_error(f.target, f.moved, options);
    if (!r.ok()) {
      state.SkipWithError(r.status().message().c_str());
      return;
    }
    if (!plausible(state, r->a_to_b, f.epsilon) || !plausible(state, r->b_to_a, f.epsilon)) return;
    state.counters["psnr_db"] = r->psnr_db();
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(2.0 * static_cast<double>(options.samples), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(f.name);
}
BENCHMARK(BM_Symmetric1M)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_SelfDistance1M(benchmark::State& state) {
  // A against itself: every face sample is on a shared face (exactly 0,
  // no query); only the vertices are queried.
  const Fixture& f = fixture();
  nmc::MetricOptions options;
  options.samples = 1'000'000;
  for (auto _ : state) {
    nmc::Result<nmc::OneSidedError> e = nmc::measure_one_sided(f.target, f.target, options);
    if (!e.ok() || e->max != 0) {
      state.SkipWithError("self-distance is not 0");
      return;
    }
  }
  state.SetLabel(f.name);
}
BENCHMARK(BM_SelfDistance1M)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
