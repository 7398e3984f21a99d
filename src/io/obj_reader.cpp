// SPDX-License-Identifier: MIT
// obj_reader.cpp — Wavefront OBJ geometry: `v x y z [w]` and `f` records with
// `a`, `a/t`, `a//n`, `a/t/n` corners (1-based, or negative = relative to the
// vertices read so far). Polygons are fan-triangulated; every other record is
// ignored.
#include <cstdint>
#include <string>

#include "io/mesh_formats.h"
#include "io/text_cursor.h"

namespace nmc::detail {
namespace {

constexpr std::string_view kFormat = "obj";

// Records we skip must still look like OBJ keywords (vt, usemtl, g, ...):
// a line of binary garbage is an error, not an ignored record.
bool is_keyword(std::string_view token) {
  if (token.empty()) return false;
  for (char c : token) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return !(token[0] >= '0' && token[0] <= '9');
}

// An optional texture/normal index after the vertex index: empty or an
// integer. Only the syntax is checked; vt/vn are not read.
bool is_optional_index(std::string_view part) {
  if (part.empty()) return true;
  std::int64_t ignored = 0;
  return parse_integer(part, ignored) == NumberParse::Ok;
}

}  // namespace

Result<TriangleMesh> parse_obj(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return parse_error("obj: empty file");
  TextCursor cursor(bytes, kFormat, '#');
  TriangleMesh mesh;
  // Positive indices may refer to vertices defined later in the file; the
  // largest one is checked at the end, against the final vertex count.
  std::uint64_t max_positive_index = 0;
  std::size_t max_positive_line = 0;

  while (cursor.next_content_line()) {
    const std::string_view keyword = cursor.next_token();
    if (keyword == "v") {
      double values[7] = {};
      int n = 0;
      for (std::string_view token = cursor.next_token(); !token.empty(); token = cursor.next_token()) {
        if (n == 7) return cursor.error("too many values in a 'v' record");
        const NumberParse parsed = parse_double(token, values[n]);
        if (parsed == NumberParse::OutOfRange)
          return cursor.error("coordinate " + quote_token(token) + " out of range");
        if (parsed != NumberParse::Ok) return cursor.error("invalid coordinate " + quote_token(token));
        ++n;
      }
      // 3 or 4 (x y z w); 6 or 7 is the common "x y z r g b" colour extension.
      if (n != 3 && n != 4 && n != 6 && n != 7) {
        return cursor.error("'v' record with " + std::to_string(n) + " values (expected x y z [w])");
      }
      for (int axis = 0; axis < 3; ++axis) {
        if (!std::isfinite(values[axis])) return cursor.error("non-finite vertex coordinate");
      }
      if (mesh.positions.size() >= std::numeric_limits<std::uint32_t>::max()) {
        return resource_limit("obj: line " + std::to_string(cursor.line_number()) +
                              ": more vertices than the 32-bit index range");
      }
      mesh.positions.push_back({values[0], values[1], values[2]});
    } else if (keyword == "f") {
      const std::uint64_t defined = mesh.positions.size();
      FanTriangulation fan;
      std::uint64_t corners = 0;
      for (std::string_view token = cursor.next_token(); !token.empty(); token = cursor.next_token(), ++corners) {
        const std::size_t slash = token.find('/');
        const std::string_view vertex_part = token.substr(0, slash);
        if (slash != std::string_view::npos) {
          const std::string_view rest = token.substr(slash + 1);
          const std::size_t slash2 = rest.find('/');
          const std::string_view texture_part = rest.substr(0, slash2);
          const std::string_view normal_part =
              slash2 == std::string_view::npos ? std::string_view() : rest.substr(slash2 + 1);
          if (!is_optional_index(texture_part) || !is_optional_index(normal_part) ||
              normal_part.find('/') != std::string_view::npos ||
              (slash2 != std::string_view::npos && normal_part.empty())) {
            return cursor.error("invalid face corner " + quote_token(token) + " (expected v, v/t, v//n or v/t/n)");
          }
        }
        std::int64_t index = 0;
        const NumberParse parsed = parse_integer(vertex_part, index);
        if (parsed == NumberParse::Invalid) return cursor.error("invalid face corner " + quote_token(token));
        std::uint64_t zero_based = 0;
        if (parsed == NumberParse::OutOfRange || index > std::int64_t{std::numeric_limits<std::uint32_t>::max()}) {
          return cursor.error("vertex index " + std::string(vertex_part.substr(0, 24)) + " out of range");
        } else if (index == 0) {
          return cursor.error("vertex index 0 is invalid (OBJ indices start at 1)");
        } else if (index < 0) {
          // Relative: -1 is the last vertex read so far.
          const std::uint64_t back = static_cast<std::uint64_t>(-(index + 1)) + 1;
          if (back > defined) {
            return cursor.error("relative vertex index " + std::to_string(index) + " out of range (" +
                                std::to_string(defined) + " vertices defined so far)");
          }
          zero_based = defined - back;
        } else {
          zero_based = static_cast<std::uint64_t>(index) - 1;
          if (static_cast<std::uint64_t>(index) > max_positive_index) {
            max_positive_index = static_cast<std::uint64_t>(index);
            max_positive_line = cursor.line_number();
          }
        }
        fan.add(corners, static_cast<std::uint32_t>(zero_based), mesh.triangles);
      }
      if (corners < 3) return cursor.error("face with " + std::to_string(corners) + " corners (at least 3 needed)");
    } else if (!is_keyword(keyword)) {
      return cursor.error("unexpected record " + quote_token(keyword));
    }
    // Anything else (vt, vn, vp, g, o, s, usemtl, mtllib, l, p, ...) is ignored.
  }

  if (max_positive_index > mesh.positions.size()) {
    return parse_error("obj: line " + std::to_string(max_positive_line) + ": vertex index " +
                       std::to_string(max_positive_index) + " out of range [1, " +
                       std::to_string(mesh.positions.size()) + "]");
  }
  if (mesh.positions.empty()) return parse_error("obj: no vertex ('v') records");
  return mesh;
}

}  // namespace nmc::detail
