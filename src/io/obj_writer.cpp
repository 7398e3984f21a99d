// SPDX-License-Identifier: MIT
// obj_writer.cpp — Wavefront OBJ: "v x y z" and "f a b c" (1-based) records.
#include <string>

#include "io/mesh_formats.h"
#include "io/text_writer.h"

namespace nmc::detail {

std::string serialize_obj(const TriangleMesh& mesh) {
  std::string out;
  // Typical line lengths; only a capacity hint.
  out.reserve(32 + mesh.positions.size() * 40 + mesh.triangles.size() * 24);
  out += "# written by nmc\n";
  append_vertex_lines(out, mesh.positions, "v ");
  append_triangle_lines(out, mesh.triangles, "f ", 1);
  return out;
}

}  // namespace nmc::detail
