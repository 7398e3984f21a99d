// See kernel_point.h.
#include "remesh/kernel_point.h"

#include <cmath>
#include <limits>
#include <vector>

namespace nmc {

std::optional<Vec3d> max_min_area_point(Vec3d center, Vec3d plane_normal, std::span<const KernelFace> faces,
                                        double* min_area) {
  const Vec3d axis = std::abs(plane_normal.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
  const Vec3d e = cross(plane_normal, axis);
  const Vec3d u1 = e / norm(e), u2 = cross(plane_normal, u1);
  // With a' = a − center, b' = b − center and x' = x − center:
  // ½ n·((a' − x') × (b' − x')) = ½ n·(a' × b') + x'·(½ n × (b' − a')).
  struct Affine {
    double c, gs, gt;
  };
  std::vector<Affine> fs;
  fs.reserve(faces.size());
  for (const KernelFace& f : faces) {
    const Vec3d a = f.a - center, b = f.b - center;
    const Vec3d g = 0.5 * cross(f.normal, b - a);
    fs.push_back({0.5 * dot(f.normal, cross(a, b)), dot(g, u1), dot(g, u2)});
  }
  double best = -std::numeric_limits<double>::infinity(), best_s = 0, best_t = 0;
  bool found = false;
  const std::size_t n = fs.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        // Areas i, j and k equal: (g_i − g_j)·x = c_j − c_i, (g_i − g_k)·x = c_k − c_i.
        const double a11 = fs[i].gs - fs[j].gs, a12 = fs[i].gt - fs[j].gt, r1 = fs[j].c - fs[i].c;
        const double a21 = fs[i].gs - fs[k].gs, a22 = fs[i].gt - fs[k].gt, r2 = fs[k].c - fs[i].c;
        const double det = a11 * a22 - a12 * a21;
        if (!(std::abs(det) > 0)) continue;
        const double s = (r1 * a22 - r2 * a12) / det, t = (a11 * r2 - a21 * r1) / det;
        if (!std::isfinite(s) || !std::isfinite(t)) continue;
        double smallest = std::numeric_limits<double>::infinity();
        for (const Affine& g : fs) smallest = std::min(smallest, g.c + g.gs * s + g.gt * t);
        if (smallest > best) {
          best = smallest;
          best_s = s;
          best_t = t;
          found = true;
        }
      }
  if (!found) return std::nullopt;
  if (min_area) *min_area = best;
  return center + best_s * u1 + best_t * u2;
}

}  // namespace nmc
