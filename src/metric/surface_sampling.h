// surface_sampling.h — the METRO sample set of a surface: every referenced
// vertex, then area-uniform random points on the faces.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998).
//
// The sequence of samples is cut into fixed chunks of kSampleChunk samples,
// and chunk k draws its random numbers from its own stream, seeded from
// (seed, k). Any chunk can thus be generated alone, by any thread, and the
// sample set depends on the seed only — never on the number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "nmc/mesh.h"

namespace nmc::detail {

inline constexpr std::size_t kSampleChunk = 4096;

// A sample point and the face it lies on (kVertexSample for a vertex).
struct SurfaceSample {
  static constexpr std::uint32_t kVertexSample = 0xFFFFFFFFu;
  Vec3d p;
  std::uint32_t face = kVertexSample;
};

// xoshiro256** (Blackman, Vigna 2018), seeded through splitmix64: small,
// fast, and fully specified, so every platform draws the same numbers (the
// standard <random> engines are, but its distributions are not).
class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed);
  std::uint64_t next();
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t s_[4];
};

// The seed of chunk `chunk`'s stream: distinct chunks get unrelated streams.
std::uint64_t chunk_stream_seed(std::uint64_t seed, std::uint64_t chunk);

class SurfaceSampler {
 public:
  // \pre every index of mesh.triangles is < mesh.positions.size().
  explicit SurfaceSampler(const TriangleMesh& mesh);

  // Referenced vertices, in increasing index order.
  std::size_t vertex_count() const { return vertices_.size(); }
  // Sum of the face areas (times 2: the factor does not matter for sampling).
  double total_double_area() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  // The size of the sample set for a request of `requested` face points:
  // every referenced vertex besides them, so vertex_count() + requested.
  std::size_t sample_count(std::size_t requested) const;

  // Appends to `out` the samples of chunk `chunk` (indices [chunk·kSampleChunk,
  // min(total, (chunk+1)·kSampleChunk))) of the sequence of `total` samples.
  // Samples 0 .. vertex_count()−1 are the referenced vertices; the others are
  // area-uniform face points. \pre total_double_area() > 0.
  void generate_chunk(std::uint64_t seed, std::size_t chunk, std::size_t total, std::vector<SurfaceSample>& out) const;

  // One area-uniform point from three uniforms in [0, 1): `u_face` picks the
  // face by area (binary search in the cumulative areas; zero-area faces
  // have an empty interval and are never hit), (r1, r2) the point by the
  // square-root warp (Turk, "Generating random points in triangles", 1990).
  SurfaceSample face_point(double u_face, double r1, double r2) const;

 private:
  const TriangleMesh& mesh_;
  std::vector<std::uint32_t> vertices_;
  std::vector<double> cumulative_;  // cumulative_[f] = Σ_{g ≤ f} 2·area(g)
  std::size_t last_positive_face_ = 0;
};

}  // namespace nmc::detail
