// SPDX-License-Identifier: MIT
// off_writer.cpp — ASCII OFF, in the layout of ../shared/data/meshes:
// "OFF", "V F 0", "x y z" lines, "3 a b c" lines.
#include <string>

#include "io/mesh_formats.h"
#include "io/text_writer.h"

namespace nmc::detail {

std::string serialize_off(const TriangleMesh& mesh) {
  std::string out;
  // Typical line lengths; only a capacity hint.
  out.reserve(32 + mesh.positions.size() * 40 + mesh.triangles.size() * 24);
  out += "OFF\n";
  append_uint(out, mesh.positions.size());
  out += ' ';
  append_uint(out, mesh.triangles.size());
  out += " 0\n";
  append_vertex_lines(out, mesh.positions, "");
  append_triangle_lines(out, mesh.triangles, "3 ", 0);
  return out;
}

}  // namespace nmc::detail
