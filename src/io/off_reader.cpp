// SPDX-License-Identifier: MIT
// off_reader.cpp — ASCII OFF: "OFF", "V F [E]", V lines "x y z", F lines
// "n i1 .. in [colour]". Line-oriented; '#' comments and blank lines allowed
// anywhere; the counts may follow "OFF" on the same line.
#include <cstdint>
#include <string>

#include "io/mesh_formats.h"
#include "io/text_cursor.h"

namespace nmc::detail {
namespace {

constexpr std::string_view kFormat = "off";

// Reads the "V F [E]" counts from the rest of the current line.
Status parse_counts(TextCursor& cursor, std::uint64_t& vertex_count, std::uint64_t& face_count) {
  std::uint64_t counts[3] = {0, 0, 0};
  int n = 0;
  for (std::string_view token = cursor.next_token(); !token.empty(); token = cursor.next_token()) {
    if (n == 3) return cursor.error("unexpected value " + quote_token(token) + " after the counts 'V F E'");
    if (parse_integer(token, counts[n]) != NumberParse::Ok) {
      return cursor.error("invalid count " + quote_token(token) + " (expected 'V F E', non-negative integers)");
    }
    ++n;
  }
  if (n < 2) return cursor.error("missing counts (expected 'V F E')");
  vertex_count = counts[0];
  face_count = counts[1];
  return ok_status();
}

}  // namespace

Result<TriangleMesh> parse_off(std::span<const std::uint8_t> bytes) {
  TextCursor cursor(bytes, kFormat, '#');
  if (!cursor.next_content_line()) return parse_error("off: empty file (expected 'OFF')");
  const std::string_view magic = cursor.next_token();
  if (magic != "OFF") {
    if (magic.size() > 3 && magic.substr(magic.size() - 3) == "OFF") {
      return unsupported_format("off: line " + std::to_string(cursor.line_number()) + ": unsupported OFF variant " +
                                quote_token(magic) + " (only plain OFF is read)");
    }
    return cursor.error("missing 'OFF' header, found " + quote_token(magic));
  }

  std::uint64_t vertex_count = 0, face_count = 0;
  if (cursor.line_done() && !cursor.next_content_line()) return cursor.error("missing counts (expected 'V F E')");
  NMC_RETURN_IF_ERROR(parse_counts(cursor, vertex_count, face_count));

  // A vertex line holds 3 scalars, a face line at least 4: reject counts the
  // remaining bytes cannot hold before reserving anything (+1: the last line
  // may lack its newline).
  std::uint64_t vertex_bytes = 0, face_bytes = 0, needed = 0;
  if (!checked_mul(vertex_count, 3 * kMinAsciiScalarBytes, vertex_bytes) ||
      !checked_mul(face_count, 4 * kMinAsciiScalarBytes, face_bytes) ||
      !checked_add(vertex_bytes, face_bytes, needed) || needed > cursor.remaining_bytes() + 1) {
    return cursor.error("counts " + std::to_string(vertex_count) + " vertices, " + std::to_string(face_count) +
                        " faces need more than the " + std::to_string(cursor.remaining_bytes()) +
                        " bytes left in the file");
  }
  if (vertex_count > std::numeric_limits<std::uint32_t>::max()) {
    return resource_limit("off: line " + std::to_string(cursor.line_number()) + ": " + std::to_string(vertex_count) +
                          " vertices exceed the 32-bit index range");
  }

  TriangleMesh mesh;
  mesh.positions.reserve(static_cast<std::size_t>(vertex_count));
  mesh.triangles.reserve(static_cast<std::size_t>(face_count));

  for (std::uint64_t v = 0; v < vertex_count; ++v) {
    if (!cursor.next_content_line()) {
      return cursor.error("unexpected end of file after " + std::to_string(v) + " of " + std::to_string(vertex_count) +
                          " vertices");
    }
    Vec3d p;
    for (int axis = 0; axis < 3; ++axis) {
      const std::string_view token = cursor.next_token();
      if (token.empty()) return cursor.error("vertex has fewer than 3 coordinates");
      double value = 0;
      const NumberParse parsed = parse_double(token, value);
      if (parsed == NumberParse::OutOfRange) return cursor.error("coordinate " + quote_token(token) + " out of range");
      if (parsed != NumberParse::Ok) return cursor.error("invalid coordinate " + quote_token(token));
      if (!std::isfinite(value)) return cursor.error("non-finite coordinate " + quote_token(token));
      p[axis] = value;
    }
    if (!cursor.line_done()) {
      return cursor.error("unexpected value " + quote_token(cursor.next_token()) + " after the 3 vertex coordinates");
    }
    mesh.positions.push_back(p);
  }

  const std::uint64_t n_vertices = vertex_count;
  for (std::uint64_t f = 0; f < face_count; ++f) {
    if (!cursor.next_content_line()) {
      return cursor.error("unexpected end of file after " + std::to_string(f) + " of " + std::to_string(face_count) +
                          " faces");
    }
    const std::string_view count_token = cursor.next_token();
    std::uint64_t corners = 0;
    if (parse_integer(count_token, corners) != NumberParse::Ok) {
      return cursor.error("invalid face corner count " + quote_token(count_token));
    }
    NMC_RETURN_IF_ERROR(read_face_indices(cursor, corners, n_vertices, mesh.triangles));
    // Whatever follows the indices is a per-face colour; it is ignored, but it
    // must be numeric, so a misplaced line is not silently swallowed.
    for (std::string_view token = cursor.next_token(); !token.empty(); token = cursor.next_token()) {
      double ignored = 0;
      if (parse_double(token, ignored) == NumberParse::Invalid) {
        return cursor.error("unexpected value " + quote_token(token) + " after the face indices");
      }
    }
  }

  if (cursor.next_content_line()) {
    return cursor.error("unexpected data " + quote_token(cursor.next_token()) + " after the declared " +
                        std::to_string(vertex_count) + " vertices and " + std::to_string(face_count) + " faces");
  }
  return mesh;
}

}  // namespace nmc::detail
