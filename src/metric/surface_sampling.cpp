// surface_sampling.cpp — METRO vertex + area-uniform face samples.
//
// This work is based on: Cignoni, Rocchini, Scopigno, "Metro: measuring error
// on simplified surfaces" (1998).
#include "metric/surface_sampling.h"

#include <algorithm>
#include <cmath>

namespace nmc::detail {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Xoshiro256::Xoshiro256(std::uint64_t seed) {
  // splitmix64 never yields four zero words from one seed, so the xoshiro
  // state is never the all-zero fixed point.
  for (std::uint64_t& word : s_) word = splitmix64(seed);
}

std::uint64_t Xoshiro256::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

std::uint64_t chunk_stream_seed(std::uint64_t seed, std::uint64_t chunk) {
  // Two rounds of splitmix64 over (seed, chunk): neighbouring seeds and
  // neighbouring chunks land far apart.
  std::uint64_t state = seed;
  std::uint64_t h = splitmix64(state);
  state = h ^ (chunk * 0xD1B54A32D192ED03ull);
  return splitmix64(state);
}

SurfaceSampler::SurfaceSampler(const TriangleMesh& mesh) : mesh_(mesh) {
  std::vector<bool> used(mesh.positions.size(), false);
  cumulative_.reserve(mesh.triangles.size());
  double sum = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    for (std::uint32_t v : t) used[v] = true;
    const Vec3d& a = mesh.positions[t[0]];
    const double area2 = norm(cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a));
    if (area2 > 0) last_positive_face_ = f;
    sum += area2;
    cumulative_.push_back(sum);
  }
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (used[v]) vertices_.push_back(static_cast<std::uint32_t>(v));
  }
}

std::size_t SurfaceSampler::sample_count(std::size_t requested) const { return vertices_.size() + requested; }

SurfaceSample SurfaceSampler::face_point(double u_face, double r1, double r2) const {
  const double x = u_face * cumulative_.back();
  // The first face whose cumulative area exceeds x: a zero-area face has the
  // same cumulative value as its predecessor, so it can never be first.
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), x);
  // x < total in exact arithmetic; rounding of u·total may reach it.
  const std::size_t f =
      it == cumulative_.end() ? last_positive_face_ : static_cast<std::size_t>(it - cumulative_.begin());
  const Triangle& t = mesh_.triangles[f];
  const Vec3d& a = mesh_.positions[t[0]];
  const Vec3d& b = mesh_.positions[t[1]];
  const Vec3d& c = mesh_.positions[t[2]];
  // With s = √r1, (1 − s, s(1 − r2), s·r2) is uniform over the triangle.
  const double s = std::sqrt(r1);
  return {(1 - s) * a + (s * (1 - r2)) * b + (s * r2) * c, static_cast<std::uint32_t>(f)};
}

void SurfaceSampler::generate_chunk(std::uint64_t seed, std::size_t chunk, std::size_t total,
                                    std::vector<SurfaceSample>& out) const {
  const std::size_t begin = chunk * kSampleChunk;
  const std::size_t end = std::min(total, begin + kSampleChunk);
  Xoshiro256 rng(chunk_stream_seed(seed, chunk));
  for (std::size_t i = begin; i < end; ++i) {
    if (i < vertices_.size()) {
      out.push_back({mesh_.positions[vertices_[i]], SurfaceSample::kVertexSample});
      continue;
    }
    const double u = rng.uniform();
    const double r1 = rng.uniform();
    const double r2 = rng.uniform();
    out.push_back(face_point(u, r1, r2));
  }
}

}  // namespace nmc::detail
