// SPDX-License-Identifier: MIT
// text_writer.h — number formatting for the text writers (OBJ, OFF, ascii
// PLY). std::to_chars gives the shortest decimal that reads back to the same
// double, independent of the locale, so text round trips are bit-exact.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include "nmc/mesh.h"

namespace nmc::detail {

inline void append_double(std::string& out, double value) {
  char buffer[32];  // the shortest form of any double takes at most 24 chars
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

inline void append_uint(std::string& out, std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

// One line per vertex, "<prefix>x y z", and one per triangle, "<prefix>a b c"
// with `index_base` added to each index (OBJ counts from 1): the element
// lines of all three text formats.
inline void append_vertex_lines(std::string& out, const std::vector<Vec3d>& positions, const char* prefix) {
  for (const Vec3d& p : positions) {
    out += prefix;
    append_double(out, p.x);
    out += ' ';
    append_double(out, p.y);
    out += ' ';
    append_double(out, p.z);
    out += '\n';
  }
}

inline void append_triangle_lines(std::string& out, const std::vector<Triangle>& triangles, const char* prefix,
                                  std::uint64_t index_base) {
  for (const Triangle& t : triangles) {
    out += prefix;
    append_uint(out, std::uint64_t{t[0]} + index_base);
    out += ' ';
    append_uint(out, std::uint64_t{t[1]} + index_base);
    out += ' ';
    append_uint(out, std::uint64_t{t[2]} + index_base);
    out += '\n';
  }
}

}  // namespace nmc::detail
