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
  for (const Vec3d& p : mesh.positions) {
    out += "v ";
    append_double(out, p.x);
    out += ' ';
    append_double(out, p.y);
    out += ' ';
    append_double(out, p.z);
    out += '\n';
  }
  for (const Triangle& t : mesh.triangles) {
    out += "f ";
    append_uint(out, std::uint64_t{t[0]} + 1);
    out += ' ';
    append_uint(out, std::uint64_t{t[1]} + 1);
    out += ' ';
    append_uint(out, std::uint64_t{t[2]} + 1);
    out += '\n';
  }
  return out;
}

}  // namespace nmc::detail
