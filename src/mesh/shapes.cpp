// Named test shapes (pmp-library style shape generators). All outward-oriented
// where closed; deterministic.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "nmc/generate.h"

namespace nmc {

TriangleMesh make_icosahedron(double radius) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  mesh.positions = {{-1, phi, 0},  {1, phi, 0},  {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi},  {0, 1, phi},
                    {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1},  {phi, 0, 1},  {-phi, 0, -1}, {-phi, 0, 1}};
  for (Vec3d& p : mesh.positions) p = p * (radius / norm(p));
  mesh.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return mesh;
}

TriangleMesh make_icosphere(int subdivisions, double radius) {
  TriangleMesh mesh = make_icosahedron(radius);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      Vec3d p = 0.5 * (mesh.positions[a] + mesh.positions[b]);
      mesh.positions.push_back(p * (radius / norm(p)));
      auto index = static_cast<std::uint32_t>(mesh.positions.size() - 1);
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<Triangle> finer;
    finer.reserve(mesh.triangles.size() * 4);
    for (const Triangle& t : mesh.triangles) {
      std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  return mesh;
}

TriangleMesh make_torus(int major_segments, int minor_segments, double major_radius, double minor_radius) {
  TriangleMesh mesh;
  const int nu = major_segments, nv = minor_segments;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      double r = major_radius + minor_radius * std::cos(v);
      mesh.positions.push_back({r * std::cos(u), r * std::sin(u), minor_radius * std::sin(v)});
    }
  auto index = [&](int i, int j) { return static_cast<std::uint32_t>(((i % nu) * nv) + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

TriangleMesh make_plane_grid(int n, double size) {
  TriangleMesh mesh;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.positions.push_back({size * i / n, size * j / n, 0.0});
  auto index = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

TriangleMesh make_open_cylinder(int segments, int rings, double radius, double height) {
  TriangleMesh mesh;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      double angle = 2 * std::numbers::pi * s / segments;
      mesh.positions.push_back(
          {radius * std::cos(angle), radius * std::sin(angle), height * (static_cast<double>(r) / rings - 0.5)});
    }
  auto index = [&](int r, int s) { return static_cast<std::uint32_t>(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      std::uint32_t a = index(r, s), b = index(r, s + 1), c = index(r + 1, s + 1), d = index(r + 1, s);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

TriangleMesh make_two_spheres(int subdivisions) {
  TriangleMesh mesh = make_icosphere(subdivisions);
  const auto offset = static_cast<std::uint32_t>(mesh.positions.size());
  const std::size_t num_vertices = mesh.positions.size(), num_faces = mesh.triangles.size();
  for (std::size_t v = 0; v < num_vertices; ++v) mesh.positions.push_back(mesh.positions[v] + Vec3d{3, 0, 0});
  for (std::size_t f = 0; f < num_faces; ++f) {
    Triangle t = mesh.triangles[f];
    mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return mesh;
}

}  // namespace nmc
