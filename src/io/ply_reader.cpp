// SPDX-License-Identifier: MIT
// ply_reader.cpp — PLY 1.0 (ascii, binary_little_endian, binary_big_endian).
//
// Reads x, y, z of the "vertex" element (any scalar type) and the
// vertex_indices / vertex_index list of the "face" element; every other
// element and property is skipped, lists included. Polygons are
// fan-triangulated.
//
// Hardening: the header's counts are checked against the bytes after
// end_header (exact record size for binary elements without lists, a lower
// bound otherwise; 2 bytes per ascii value) before anything is allocated, and
// every binary read is bounds-checked.
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/mesh_formats.h"
#include "io/text_cursor.h"

namespace nmc::detail {
namespace {

constexpr std::string_view kFormat = "ply";

enum class PlyType : std::uint8_t { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

struct PlyTypeName {
  std::string_view name;
  PlyType type;
};
constexpr std::array<PlyTypeName, 16> kTypeNames = {{
    {"char", PlyType::Int8},
    {"int8", PlyType::Int8},
    {"uchar", PlyType::Uint8},
    {"uint8", PlyType::Uint8},
    {"short", PlyType::Int16},
    {"int16", PlyType::Int16},
    {"ushort", PlyType::Uint16},
    {"uint16", PlyType::Uint16},
    {"int", PlyType::Int32},
    {"int32", PlyType::Int32},
    {"uint", PlyType::Uint32},
    {"uint32", PlyType::Uint32},
    {"float", PlyType::Float32},
    {"float32", PlyType::Float32},
    {"double", PlyType::Float64},
    {"float64", PlyType::Float64},
}};

bool parse_type(std::string_view name, PlyType& type) {
  for (const PlyTypeName& entry : kTypeNames) {
    if (entry.name == name) {
      type = entry.type;
      return true;
    }
  }
  return false;
}

std::size_t type_size(PlyType type) {
  switch (type) {
    case PlyType::Int8:
    case PlyType::Uint8: return 1;
    case PlyType::Int16:
    case PlyType::Uint16: return 2;
    case PlyType::Int32:
    case PlyType::Uint32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 1;
}

bool is_integer_type(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

enum class Encoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

// What the reader does with a property.
enum class Role { Skip, X, Y, Z, FaceIndices };

struct Property {
  std::string name;
  bool is_list = false;
  PlyType type = PlyType::Float32;      // value type (item type for lists)
  PlyType count_type = PlyType::Uint8;  // lists only
  Role role = Role::Skip;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;  // header line, for messages
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after "end_header\n"
  std::size_t lines = 0;        // header lines, so ascii data starts at line lines + 1
  std::uint64_t vertex_count = 0;
};

Status header_error(std::size_t line, const std::string& what) {
  return parse_error("ply: line " + std::to_string(line) + ": " + what);
}

Result<Header> parse_header(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return parse_error("ply: empty file");
  Header header;
  // The header is text, but the data after it may be binary: walk it line by
  // line ourselves and stop right after end_header.
  const char* data = reinterpret_cast<const char*>(bytes.data());
  std::size_t pos = 0;
  bool have_format = false, done = false, seen_vertex = false, seen_face = false;
  while (!done) {
    if (pos >= bytes.size()) return header_error(header.lines, "missing end_header");
    // The last header line may lack its newline when no data follows.
    const void* newline = std::memchr(data + pos, '\n', bytes.size() - pos);
    const std::size_t end = newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - data) : bytes.size();
    ++header.lines;
    TextCursor line(bytes.subspan(0, end), kFormat, '\0', pos, header.lines);
    line.next_content_line();
    pos = newline ? end + 1 : end;
    const std::size_t n = header.lines;
    const std::string_view keyword = line.next_token();
    if (n == 1) {
      if (keyword != "ply" || !line.line_done()) return parse_error("ply: line 1: not a PLY file (no 'ply' magic)");
      continue;
    }
    if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) continue;
    if (keyword == "format") {
      const std::string_view encoding = line.next_token();
      const std::string_view version = line.next_token();
      if (have_format) return header_error(n, "duplicate format line");
      if (encoding == "ascii") {
        header.encoding = Encoding::Ascii;
      } else if (encoding == "binary_little_endian") {
        header.encoding = Encoding::BinaryLittleEndian;
      } else if (encoding == "binary_big_endian") {
        header.encoding = Encoding::BinaryBigEndian;
      } else {
        return unsupported_format("ply: line " + std::to_string(n) + ": unsupported format " + quote_token(encoding));
      }
      if (version != "1.0" || !line.line_done()) {
        return unsupported_format("ply: line " + std::to_string(n) + ": unsupported format version " +
                                  quote_token(version) + " (expected 1.0)");
      }
      have_format = true;
    } else if (keyword == "element") {
      if (!have_format) return header_error(n, "element before the format line");
      Element element;
      element.name = std::string(line.next_token());
      const std::string_view count = line.next_token();
      if (element.name.empty() || parse_integer(count, element.count) != NumberParse::Ok || !line.line_done()) {
        return header_error(n, "malformed element line (expected 'element <name> <count>')");
      }
      // Only the elements we read must be unique; tracking just those keeps
      // the header scan linear in the number of elements.
      if (element.name == "vertex" || element.name == "face") {
        bool& seen = element.name == "vertex" ? seen_vertex : seen_face;
        if (seen) return header_error(n, "duplicate element " + quote_token(element.name));
        seen = true;
      }
      element.line = n;
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) return header_error(n, "property before any element");
      Property property;
      std::string_view type = line.next_token();
      if (type == "list") {
        property.is_list = true;
        const std::string_view count_type = line.next_token();
        if (!parse_type(count_type, property.count_type)) {
          return header_error(n, "unknown list count type " + quote_token(count_type));
        }
        if (!is_integer_type(property.count_type)) {
          return header_error(n, "list count type " + quote_token(count_type) + " is not an integer type");
        }
        type = line.next_token();
      }
      if (!parse_type(type, property.type)) return header_error(n, "unknown property type " + quote_token(type));
      property.name = std::string(line.next_token());
      if (property.name.empty() || !line.line_done()) return header_error(n, "malformed property line");
      header.elements.back().properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      if (!line.line_done()) return header_error(n, "unexpected text after end_header");
      done = true;
    } else {
      return header_error(n, "unknown header keyword " + quote_token(keyword));
    }
  }
  if (!have_format) return header_error(header.lines, "missing format line");
  header.data_offset = pos;
  return header;
}

// Assigns roles (x, y, z, face indices), validates the element layout and
// checks every declared count against the bytes after the header.
Status resolve_header(Header& header, std::uint64_t data_bytes) {
  bool have_vertex = false;
  std::uint64_t needed = 0;  // lower bound on the data bytes, summed over elements
  for (Element& element : header.elements) {
    if (element.properties.empty() && element.count > 0) {
      return header_error(element.line, "element " + quote_token(element.name) + " has no properties");
    }
    if (element.name == "vertex") {
      have_vertex = true;
      header.vertex_count = element.count;
      const std::array<std::string_view, 3> axes = {"x", "y", "z"};
      for (int axis = 0; axis < 3; ++axis) {
        Property* found = nullptr;
        for (Property& property : element.properties) {
          if (property.name == axes[static_cast<std::size_t>(axis)] && !found) found = &property;
        }
        if (!found)
          return header_error(element.line, "vertex element has no property '" +
                                                std::string(axes[static_cast<std::size_t>(axis)]) + "'");
        if (found->is_list) return header_error(element.line, "vertex property '" + found->name + "' is a list");
        found->role = axis == 0 ? Role::X : (axis == 1 ? Role::Y : Role::Z);
      }
    } else if (element.name == "face") {
      Property* found = nullptr;
      for (Property& property : element.properties) {
        if ((property.name == "vertex_indices" || property.name == "vertex_index") && !found) found = &property;
      }
      if (!found) return header_error(element.line, "face element has no vertex_indices list");
      if (!found->is_list) return header_error(element.line, "face property '" + found->name + "' is not a list");
      if (!is_integer_type(found->type)) {
        return header_error(element.line, "face index type of '" + found->name + "' is not an integer type");
      }
      found->role = Role::FaceIndices;
    }

    std::uint64_t record_bytes = 0;
    for (const Property& property : element.properties) {
      if (header.encoding == Encoding::Ascii) {
        record_bytes += kMinAsciiScalarBytes;
      } else {
        record_bytes += type_size(property.is_list ? property.count_type : property.type);
      }
    }
    std::uint64_t element_bytes = 0;
    // A face needs at least three indices: tighten its bound accordingly.
    for (const Property& property : element.properties) {
      if (property.role == Role::FaceIndices) {
        record_bytes += 3 * (header.encoding == Encoding::Ascii ? kMinAsciiScalarBytes : type_size(property.type));
      }
    }
    if (!checked_mul(element.count, record_bytes, element_bytes) || !checked_add(needed, element_bytes, needed) ||
        needed > data_bytes + (header.encoding == Encoding::Ascii ? 1 : 0)) {
      return header_error(element.line, "element " + quote_token(element.name) + " declares " +
                                            std::to_string(element.count) + " records, more than the " +
                                            std::to_string(data_bytes) + " bytes after the header can hold");
    }
  }
  if (!have_vertex) return header_error(header.lines, "no vertex element");
  if (header.vertex_count > std::numeric_limits<std::uint32_t>::max()) {
    return resource_limit("ply: " + std::to_string(header.vertex_count) + " vertices exceed the 32-bit index range");
  }
  return ok_status();
}

// ---- binary -----------------------------------------------------------------

class BinaryReader {
 public:
  BinaryReader(std::span<const std::uint8_t> bytes, std::size_t offset, bool big_endian)
      : bytes_(bytes), pos_(offset), swap_(big_endian != (std::endian::native == std::endian::big)) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

  bool skip(std::uint64_t n) {
    if (n > remaining()) return false;
    pos_ += static_cast<std::size_t>(n);
    return true;
  }

  // Reads a value of `type` as a double (exact for every PLY scalar type).
  bool read_double(PlyType type, double& out) {
    switch (type) {
      case PlyType::Float32: {
        float f = 0;
        if (!read_raw(f)) return false;
        out = static_cast<double>(f);
        return true;
      }
      case PlyType::Float64: return read_raw(out);
      default: {
        std::int64_t i = 0;
        if (!read_integer(type, i)) return false;
        out = static_cast<double>(i);
        return true;
      }
    }
  }

  // \pre is_integer_type(type)
  bool read_integer(PlyType type, std::int64_t& out) {
    switch (type) {
      case PlyType::Int8: return read_as<std::int8_t>(out);
      case PlyType::Uint8: return read_as<std::uint8_t>(out);
      case PlyType::Int16: return read_as<std::int16_t>(out);
      case PlyType::Uint16: return read_as<std::uint16_t>(out);
      case PlyType::Int32: return read_as<std::int32_t>(out);
      case PlyType::Uint32: return read_as<std::uint32_t>(out);
      default: return false;
    }
  }

 private:
  template <typename T>
  bool read_as(std::int64_t& out) {
    T value{};
    if (!read_raw(value)) return false;
    out = static_cast<std::int64_t>(value);
    return true;
  }

  template <typename T>
  bool read_raw(T& value) {
    if (sizeof(T) > remaining()) return false;
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
    if (swap_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    std::memcpy(&value, raw, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_;
  bool swap_;
};

Status byte_error(std::size_t offset, const std::string& what) {
  return parse_error("ply: byte " + std::to_string(offset) + ": " + what);
}

Status truncated(const BinaryReader& reader, const Element& element, std::uint64_t record) {
  return byte_error(reader.position(), "unexpected end of data in element " + quote_token(element.name) + " (record " +
                                           std::to_string(record) + " of " + std::to_string(element.count) + ")");
}

Status read_binary(std::span<const std::uint8_t> bytes, const Header& header, TriangleMesh& mesh) {
  BinaryReader reader(bytes, header.data_offset, header.encoding == Encoding::BinaryBigEndian);
  for (const Element& element : header.elements) {
    const bool is_vertex = element.name == "vertex";
    bool has_role = false, has_list = false;
    std::uint64_t record_bytes = 0;
    for (const Property& property : element.properties) {
      has_role = has_role || property.role != Role::Skip;
      has_list = has_list || property.is_list;
      record_bytes += type_size(property.type);
    }
    if (!has_role && !has_list) {
      // Fixed-size records nobody reads: skip them in one step (the product
      // was bounded by the header check).
      if (!reader.skip(element.count * record_bytes)) return truncated(reader, element, 0);
      continue;
    }
    for (std::uint64_t record = 0; record < element.count; ++record) {
      Vec3d p;
      for (const Property& property : element.properties) {
        const std::size_t at = reader.position();
        if (!property.is_list) {
          if (property.role == Role::Skip) {
            if (!reader.skip(type_size(property.type))) return truncated(reader, element, record);
            continue;
          }
          double value = 0;
          if (!reader.read_double(property.type, value)) return truncated(reader, element, record);
          if (!std::isfinite(value)) return byte_error(at, "non-finite vertex coordinate");
          p[property.role == Role::X ? 0 : (property.role == Role::Y ? 1 : 2)] = value;
          continue;
        }
        std::int64_t count = 0;
        if (!reader.read_integer(property.count_type, count)) return truncated(reader, element, record);
        if (count < 0) return byte_error(at, "negative list length " + std::to_string(count));
        const std::uint64_t item_size = type_size(property.type);
        if (static_cast<std::uint64_t>(count) > reader.remaining() / item_size) {
          return truncated(reader, element, record);
        }
        if (property.role != Role::FaceIndices) {
          reader.skip(static_cast<std::uint64_t>(count) * item_size);
          continue;
        }
        if (count < 3) return byte_error(at, "face with " + std::to_string(count) + " corners (at least 3 needed)");
        FanTriangulation fan;
        for (std::int64_t c = 0; c < count; ++c) {
          const std::size_t index_at = reader.position();
          std::int64_t index = 0;
          reader.read_integer(property.type, index);  // cannot fail: the length was checked above
          if (index < 0 || static_cast<std::uint64_t>(index) >= header.vertex_count) {
            return byte_error(index_at, "face index " + std::to_string(index) + " out of range [0, " +
                                            std::to_string(header.vertex_count) + ")");
          }
          fan.add(static_cast<std::uint64_t>(c), static_cast<std::uint32_t>(index), mesh.triangles);
        }
      }
      if (is_vertex) mesh.positions.push_back(p);
    }
  }
  if (reader.remaining() != 0) {
    return byte_error(reader.position(),
                      std::to_string(reader.remaining()) + " unexpected bytes after the last element");
  }
  return ok_status();
}

// ---- ascii ------------------------------------------------------------------

Status read_ascii(std::span<const std::uint8_t> bytes, const Header& header, TriangleMesh& mesh) {
  TextCursor cursor(bytes, kFormat, '\0', header.data_offset, header.lines + 1);
  for (const Element& element : header.elements) {
    const bool is_vertex = element.name == "vertex";
    for (std::uint64_t record = 0; record < element.count; ++record) {
      if (!cursor.next_content_line()) {
        return cursor.error("unexpected end of file in element " + quote_token(element.name) + " (" +
                            std::to_string(record) + " of " + std::to_string(element.count) + " records)");
      }
      Vec3d p;
      for (const Property& property : element.properties) {
        const std::string_view token = cursor.next_token();
        if (token.empty()) {
          return cursor.error("missing value for property " + quote_token(property.name) + " of element " +
                              quote_token(element.name));
        }
        if (!property.is_list) {
          double value = 0;
          const NumberParse parsed = parse_double(token, value);
          if (parsed == NumberParse::Invalid) return cursor.error("invalid number " + quote_token(token));
          if (property.role == Role::Skip) continue;
          if (parsed == NumberParse::OutOfRange)
            return cursor.error("coordinate " + quote_token(token) + " out of range");
          if (!std::isfinite(value)) return cursor.error("non-finite coordinate " + quote_token(token));
          p[property.role == Role::X ? 0 : (property.role == Role::Y ? 1 : 2)] = value;
          continue;
        }
        std::uint64_t count = 0;
        if (parse_integer(token, count) != NumberParse::Ok)
          return cursor.error("invalid list length " + quote_token(token));
        if (property.role != Role::FaceIndices) {
          for (std::uint64_t i = 0; i < count; ++i) {
            const std::string_view item = cursor.next_token();
            double ignored = 0;
            if (item.empty()) return cursor.error("list has fewer items than its length " + std::to_string(count));
            if (parse_double(item, ignored) == NumberParse::Invalid)
              return cursor.error("invalid number " + quote_token(item));
          }
          continue;
        }
        NMC_RETURN_IF_ERROR(read_face_indices(cursor, count, header.vertex_count, mesh.triangles));
      }
      if (!cursor.line_done()) {
        return cursor.error("unexpected value " + quote_token(cursor.next_token()) + " at the end of a " +
                            quote_token(element.name) + " record");
      }
      if (is_vertex) mesh.positions.push_back(p);
    }
  }
  if (cursor.next_content_line()) {
    return cursor.error("unexpected data " + quote_token(cursor.next_token()) + " after the last element");
  }
  return ok_status();
}

}  // namespace

Result<TriangleMesh> parse_ply(std::span<const std::uint8_t> bytes) {
  NMC_ASSIGN_OR_RETURN(Header header, parse_header(bytes));
  NMC_RETURN_IF_ERROR(resolve_header(header, bytes.size() - header.data_offset));

  TriangleMesh mesh;
  // Both reservations are bounded by resolve_header's byte check.
  mesh.positions.reserve(static_cast<std::size_t>(header.vertex_count));
  for (const Element& element : header.elements) {
    if (element.name == "face") mesh.triangles.reserve(static_cast<std::size_t>(element.count));
  }
  if (header.encoding == Encoding::Ascii) {
    NMC_RETURN_IF_ERROR(read_ascii(bytes, header, mesh));
  } else {
    NMC_RETURN_IF_ERROR(read_binary(bytes, header, mesh));
  }
  return mesh;
}

}  // namespace nmc::detail
