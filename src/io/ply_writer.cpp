// SPDX-License-Identifier: MIT
// ply_writer.cpp — PLY 1.0, binary_little_endian (default) or ascii.
//
// Coordinates are written as double so a binary round trip is bit-exact;
// faces as "list uchar int" (the layout every PLY reader accepts), or
// "list uchar uint" when an index does not fit in an int.
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "io/mesh_formats.h"
#include "io/text_writer.h"

namespace nmc::detail {
namespace {

// Appends the little-endian bytes of a trivially copyable value.
template <typename T>
void append_le(std::string& out, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  }
  out.append(raw, sizeof(T));
}

}  // namespace

std::string serialize_ply(const TriangleMesh& mesh, bool ascii) {
  const bool int_indices = mesh.positions.size() <= std::size_t{std::numeric_limits<std::int32_t>::max()};
  std::string out;
  out.reserve(256 + mesh.positions.size() * (ascii ? 40 : 24) + mesh.triangles.size() * (ascii ? 24 : 13));
  out += "ply\nformat ";
  out += ascii ? "ascii" : "binary_little_endian";
  out += " 1.0\ncomment written by nmc\nelement vertex ";
  append_uint(out, mesh.positions.size());
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_uint(out, mesh.triangles.size());
  out += int_indices ? "\nproperty list uchar int vertex_indices\n" : "\nproperty list uchar uint vertex_indices\n";
  out += "end_header\n";

  if (ascii) {
    append_vertex_lines(out, mesh.positions, "");
    append_triangle_lines(out, mesh.triangles, "3 ", 0);
    return out;
  }

  for (const Vec3d& p : mesh.positions) {
    append_le(out, p.x);
    append_le(out, p.y);
    append_le(out, p.z);
  }
  for (const Triangle& t : mesh.triangles) {
    append_le(out, std::uint8_t{3});
    // Same bytes for int and uint when the value fits (checked above).
    for (std::uint32_t index : t) append_le(out, index);
  }
  return out;
}

}  // namespace nmc::detail
