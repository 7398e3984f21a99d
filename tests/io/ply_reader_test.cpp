// SPDX-License-Identifier: MIT
// ply_reader_test.cpp — the PLY reader: ascii and both binary byte orders,
// every scalar type, skipped properties and elements, and each malformed case
// with its StatusCode and located message.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "io/mesh_invariant.h"
#include "nmc/io.h"
#include "support/test_support.h"

namespace nmc {
namespace {

Result<TriangleMesh> parse_ply(const std::string& s) { return parse_mesh(test::as_bytes(s), MeshFormat::Ply); }

// Builds binary PLY bodies in either byte order, independent of the host.
class BinaryBody {
 public:
  explicit BinaryBody(bool big_endian) : big_endian_(big_endian) {}

  template <typename T>
  BinaryBody& put(T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big_endian_ != (std::endian::native == std::endian::big)) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    bytes_.append(raw, sizeof(T));
    return *this;
  }
  const std::string& str() const { return bytes_; }

 private:
  bool big_endian_;
  std::string bytes_;
};

const std::string kAsciiTriangleHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(PlyReader, AsciiWithExtraPropertiesAndUintCounts) {
  // Vertex: x y z red (uchar) texcoord (list); face: flags (uchar) then a
  // uint-counted index list. Only x, y, z and the indices are kept.
  const Result<TriangleMesh> mesh = read_mesh(test::test_data_dir() + "/io/tetra_extra.ply");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 4u);
  EXPECT_EQ(mesh->positions[0], (Vec3d{0, 0, 0}));
  EXPECT_EQ(mesh->positions[1], (Vec3d{1, 0, 0}));
  EXPECT_EQ(mesh->positions[2], (Vec3d{0, 1, 0}));
  EXPECT_EQ(mesh->positions[3], (Vec3d{0, 0, 1}));
  ASSERT_EQ(mesh->triangles.size(), 4u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{0, 2, 1}));
  EXPECT_EQ(mesh->triangles[1], (Triangle{0, 1, 3}));
  EXPECT_EQ(mesh->triangles[2], (Triangle{0, 3, 2}));
  EXPECT_EQ(mesh->triangles[3], (Triangle{1, 2, 3}));
}

TEST(PlyReader, AsciiPolygonIsFanTriangulated) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar uint vertex_index\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n-0.5 0.5 0\n5 0 1 2 3 4\n";
  const Result<TriangleMesh> mesh = parse_ply(text);
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->triangles.size(), 3u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(mesh->triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(mesh->triangles[2], (Triangle{0, 3, 4}));
  EXPECT_EQ(mesh->positions[4].x, -0.5);
}

TEST(PlyReader, AsciiCrLfAndZeroElements) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\ncomment crlf\r\nelement vertex 0\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nelement face 0\r\nproperty list uchar int vertex_indices\r\nend_header\r\n";
  const Result<TriangleMesh> mesh = parse_ply(text);
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  EXPECT_EQ(mesh->positions.size(), 0u);
  EXPECT_EQ(mesh->triangles.size(), 0u);
}

TEST(PlyReader, EmptyMeshWithoutFinalNewline) {
  const Result<TriangleMesh> mesh = parse_ply(
      "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nend_header");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  EXPECT_EQ(mesh->positions.size(), 0u);
  EXPECT_EQ(mesh->triangles.size(), 0u);
}

TEST(PlyReader, BinaryLittleEndianFloatCoordinates) {
  BinaryBody body(false);
  const float coords[9] = {0.1f, -2.5f, 3.0e-7f, 1.0f, 0.0f, -0.0f, 123456.789f, 1e30f, -1e-30f};
  for (float c : coords) body.put(c);
  body.put(std::uint8_t{3}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2});
  const Result<TriangleMesh> mesh = parse_ply(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
      body.str());
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 3u);
  for (int i = 0; i < 9; ++i) {
    // float -> double is exact, so equality is the right test.
    EXPECT_EQ(mesh->positions[static_cast<std::size_t>(i / 3)][i % 3], static_cast<double>(coords[i])) << i;
  }
  EXPECT_TRUE(std::signbit(mesh->positions[1].z));
  ASSERT_EQ(mesh->triangles.size(), 1u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{0, 1, 2}));
}

TEST(PlyReader, BinaryBigEndianDoublesWithExtraElementsAndLists) {
  // An element with a list before the vertices, a vertex with an extra list
  // property, a face with two lists and a trailing element: every skipped
  // byte must be accounted for, or the coordinates come out wrong.
  BinaryBody body(true);
  // element material 2: uchar id, list ushort uchar name
  body.put(std::uint8_t{1}).put(std::uint16_t{3}).put('a').put('b').put('c');
  body.put(std::uint8_t{2}).put(std::uint16_t{0});
  const double coords[12] = {0.1, 1.0 / 3.0, -1e300, 5e-324, 2.0, -0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  for (int v = 0; v < 4; ++v) {
    body.put(coords[3 * v]).put(std::int16_t{-7});  // x, then an int16 "quality"
    body.put(coords[3 * v + 1]).put(coords[3 * v + 2]);
    body.put(std::uint8_t{2}).put(0.5f).put(0.25f);  // list uchar float texcoord
  }
  // face 2: list uchar float texcoord, list uint ushort vertex_indices, int8 flag
  body.put(std::uint8_t{1}).put(9.0f).put(std::uint32_t{3}).put(std::uint16_t{0}).put(std::uint16_t{1});
  body.put(std::uint16_t{2}).put(std::int8_t{-1});
  body.put(std::uint8_t{0}).put(std::uint32_t{4}).put(std::uint16_t{3}).put(std::uint16_t{2});
  body.put(std::uint16_t{1}).put(std::uint16_t{0}).put(std::int8_t{5});
  // trailer 1: float64 a
  body.put(42.0);
  const std::string header =
      "ply\nformat binary_big_endian 1.0\ncomment written by the test\nobj_info none\n"
      "element material 2\nproperty uint8 id\nproperty list ushort uchar name\n"
      "element vertex 4\nproperty float64 x\nproperty int16 quality\nproperty double y\nproperty double z\n"
      "property list uchar float texcoord\n"
      "element face 2\nproperty list uchar float32 texcoord\nproperty list uint uint16 vertex_indices\n"
      "property char flag\nelement trailer 1\nproperty double a\nend_header\n";
  // Written to a file and read back through read_mesh, as a fixture would be.
  const std::string dir = test::make_temp_dir();
  const std::string path = dir + "/big_endian.ply";
  test::write_file_bytes(path, header + body.str());
  const Result<TriangleMesh> mesh = read_mesh(path);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 4u);
  for (int i = 0; i < 12; ++i) {
    const double got = mesh->positions[static_cast<std::size_t>(i / 3)][i % 3];
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(coords[i])) << i;
  }
  ASSERT_EQ(mesh->triangles.size(), 3u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(mesh->triangles[1], (Triangle{3, 2, 1}));
  EXPECT_EQ(mesh->triangles[2], (Triangle{3, 1, 0}));
}

TEST(PlyReader, EveryScalarTypeForCoordinatesAndIndices) {
  struct TypeCase {
    const char* name;
    int size;
    bool is_signed;
    bool is_float;
  };
  const TypeCase types[] = {
      {"char", 1, true, false},  {"int8", 1, true, false},   {"uchar", 1, false, false},  {"uint8", 1, false, false},
      {"short", 2, true, false}, {"int16", 2, true, false},  {"ushort", 2, false, false}, {"uint16", 2, false, false},
      {"int", 4, true, false},   {"int32", 4, true, false},  {"uint", 4, false, false},   {"uint32", 4, false, false},
      {"float", 4, true, true},  {"float32", 4, true, true}, {"double", 8, true, true},   {"float64", 8, true, true},
  };
  for (const bool big : {false, true}) {
    for (const TypeCase& type : types) {
      // Coordinates: x = 7 (or -7 when signed), y = 100, z = 1 of `type`;
      // indices and counts also of `type` where it is an integer type.
      BinaryBody body(big);
      auto put_value = [&](double value) {
        if (type.is_float) {
          type.size == 4 ? (void)body.put(static_cast<float>(value)) : (void)body.put(value);
        } else if (type.size == 1) {
          type.is_signed ? (void)body.put(static_cast<std::int8_t>(value))
                         : (void)body.put(static_cast<std::uint8_t>(value));
        } else if (type.size == 2) {
          type.is_signed ? (void)body.put(static_cast<std::int16_t>(value))
                         : (void)body.put(static_cast<std::uint16_t>(value));
        } else {
          type.is_signed ? (void)body.put(static_cast<std::int32_t>(value))
                         : (void)body.put(static_cast<std::uint32_t>(value));
        }
      };
      const double x = type.is_signed ? -7.0 : 7.0;
      for (int v = 0; v < 3; ++v) {
        put_value(x + v);
        put_value(100.0);
        put_value(1.0);
      }
      const std::string index_type = type.is_float ? "int" : type.name;
      if (type.is_float) {
        body.put(std::uint8_t{3}).put(std::int32_t{2}).put(std::int32_t{1}).put(std::int32_t{0});
      } else {
        put_value(3);
        put_value(2);
        put_value(1);
        put_value(0);
      }
      const std::string count_type = type.is_float ? "uchar" : type.name;
      const std::string header = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                                 " 1.0\nelement vertex 3\nproperty " + type.name + " x\nproperty " + type.name +
                                 " y\nproperty " + type.name + " z\nelement face 1\nproperty list " + count_type + " " +
                                 index_type + " vertex_indices\nend_header\n";
      const Result<TriangleMesh> mesh = parse_ply(header + body.str());
      ASSERT_TRUE(mesh.ok()) << type.name << (big ? " big" : " little") << ": " << mesh.status().message();
      ASSERT_EQ(mesh->positions.size(), 3u);
      for (std::size_t v = 0; v < 3; ++v) {
        EXPECT_EQ(mesh->positions[v], (Vec3d{x + static_cast<double>(v), 100.0, 1.0})) << type.name;
      }
      ASSERT_EQ(mesh->triangles.size(), 1u);
      EXPECT_EQ(mesh->triangles[0], (Triangle{2, 1, 0})) << type.name;
    }
  }
}

TEST(PlyReader, PointCloudWithoutFaces) {
  const Result<TriangleMesh> mesh = parse_ply(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n1 2 3\n4 5 6\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 2u);
  EXPECT_EQ(mesh->positions[1], (Vec3d{4, 5, 6}));
  EXPECT_EQ(mesh->triangles.size(), 0u);
}

TEST(PlyReader, HeaderErrors) {
  test::expect_error(parse_ply(""), StatusCode::ParseError, "empty");
  test::expect_error(parse_ply("plx\nformat ascii 1.0\nend_header\n"), StatusCode::ParseError, "ply: line 1:");
  test::expect_error(parse_ply("ply\nformat binary_middle_endian 1.0\nend_header\n"), StatusCode::UnsupportedFormat,
                     "ply: line 2: unsupported format 'binary_middle_endian'");
  test::expect_error(parse_ply("ply\nformat ascii 2.0\nend_header\n"), StatusCode::UnsupportedFormat, "line 2");
  test::expect_error(parse_ply("ply\nformat ascii 1.0\nelement vertex 0\n"), StatusCode::ParseError,
                     "missing end_header");
  test::expect_error(
      parse_ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                "property float z\nelement face 0\nproperty list float int vertex_indices\nend_header\n"),
      StatusCode::ParseError, "line 8: list count type 'float' is not an integer type");
  test::expect_error(
      parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n"),
      StatusCode::ParseError, "line 3: vertex element has no property 'z'");
  test::expect_error(
      parse_ply("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"),
      StatusCode::ParseError, "no vertex element");
  test::expect_error(parse_ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 0\nproperty list uchar int corners\nend_header\n"),
                     StatusCode::ParseError, "line 7: face element has no vertex_indices list");
  test::expect_error(parse_ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty quad x\nend_header\n"),
                     StatusCode::ParseError, "line 4: unknown property type 'quad'");
  test::expect_error(parse_ply("ply\nformat ascii 1.0\nelement vertex 1 2\nend_header\n"), StatusCode::ParseError,
                     "line 3: malformed element line");
  test::expect_error(parse_ply("ply\nformat ascii 1.0\nbogus\nend_header\n"), StatusCode::ParseError,
                     "line 3: unknown header keyword 'bogus'");
  test::expect_error(
      parse_ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nelement vertex 0\nend_header\n"),
      StatusCode::ParseError, "line 5: duplicate element 'vertex'");
  test::expect_error(parse_ply("ply\nelement vertex 0\nend_header\n"), StatusCode::ParseError,
                     "line 2: element before the format line");
}

TEST(PlyReader, HugeDeclaredCountsFailFastBeforeAllocating) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    std::string text = std::string("ply\nformat ") + format +
                       " 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n"
                       "end_header\n";
    // A file of about 100 bytes (the shortest such header is already longer).
    text.resize(std::max<std::size_t>(text.size(), 100), '0');
    const auto start = std::chrono::steady_clock::now();
    const Result<TriangleMesh> mesh = parse_ply(text);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    test::expect_error(mesh, StatusCode::ParseError, "line 3: element 'vertex' declares 4000000000 records");
    // Rejected from the header alone; generous bound for sanitizer builds.
    EXPECT_LT(seconds, 0.5) << format;
  }
  // A lower bound still applies with lists: 4e9 faces need >= 4e9 × 13 bytes.
  BinaryBody body(false);
  for (int i = 0; i < 9; ++i) body.put(0.0f);
  test::expect_error(parse_ply("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 4000000000\n"
                               "property list uchar int vertex_indices\nend_header\n" +
                               body.str()),
                     StatusCode::ParseError, "line 7: element 'face' declares 4000000000 records");
  // Counts beyond 64 bits are malformed, not a wrap-around.
  test::expect_error(parse_ply("ply\nformat ascii 1.0\nelement vertex 99999999999999999999\nend_header\n"),
                     StatusCode::ParseError, "line 3");
}

TEST(PlyReader, BinaryDataErrorsNameTheByte) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::size_t data = header.size();
  auto body_with = [&](std::int32_t last_index, float first_x) {
    BinaryBody body(false);
    body.put(first_x);
    for (int i = 1; i < 9; ++i) body.put(static_cast<float>(i));
    body.put(std::uint8_t{3}).put(std::int32_t{0}).put(std::int32_t{1}).put(last_index);
    return header + body.str();
  };
  ASSERT_TRUE(parse_ply(body_with(2, 0.0f)).ok());
  // Vertices take 36 bytes, then the count (1) and two indices (8).
  const std::size_t last_index_at = data + 36 + 1 + 8;
  test::expect_error(parse_ply(body_with(3, 0.0f)), StatusCode::ParseError,
                     "ply: byte " + std::to_string(last_index_at) + ": face index 3 out of range [0, 3)");
  test::expect_error(parse_ply(body_with(-1, 0.0f)), StatusCode::ParseError,
                     "ply: byte " + std::to_string(last_index_at) + ": face index -1 out of range [0, 3)");
  test::expect_error(parse_ply(body_with(2, std::numeric_limits<float>::quiet_NaN())), StatusCode::ParseError,
                     "ply: byte " + std::to_string(data) + ": non-finite vertex coordinate");
  test::expect_error(parse_ply(body_with(2, std::numeric_limits<float>::infinity())), StatusCode::ParseError,
                     "ply: byte " + std::to_string(data) + ": non-finite");
  // Truncated by one byte: the header's size bound already catches it. With
  // a quad (more than the 3-index lower bound) the data reader does.
  std::string full = body_with(2, 0.0f);
  test::expect_error(parse_ply(full.substr(0, full.size() - 1)), StatusCode::ParseError,
                     "ply: line 7: element 'face' declares 1 records, more than the 48 bytes");
  BinaryBody quad(false);
  for (int i = 0; i < 9; ++i) quad.put(0.0f);
  quad.put(std::uint8_t{4}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2}).put(std::int16_t{0});
  test::expect_error(
      parse_ply(header + quad.str()), StatusCode::ParseError,
      "ply: byte " + std::to_string(data + 36 + 1) + ": unexpected end of data in element 'face' (record 0 of 1)");
  test::expect_error(parse_ply(full + "x"), StatusCode::ParseError,
                     "ply: byte " + std::to_string(full.size()) + ": 1 unexpected bytes after the last element");
  // A face with two corners, and a list length far beyond the data.
  BinaryBody two(false);
  for (int i = 0; i < 9; ++i) two.put(0.0f);
  two.put(std::uint8_t{2}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{0});
  test::expect_error(parse_ply(header + two.str()), StatusCode::ParseError,
                     "ply: byte " + std::to_string(data + 36) + ": face with 2 corners");
  const std::string uint_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  BinaryBody huge(false);
  for (int i = 0; i < 9; ++i) huge.put(0.0f);
  huge.put(std::uint32_t{0xffffffffu}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2});
  test::expect_error(parse_ply(uint_header + huge.str()), StatusCode::ParseError,
                     "unexpected end of data in element 'face'");
  BinaryBody negative(false);
  for (int i = 0; i < 9; ++i) negative.put(0.0f);
  negative.put(std::int32_t{-3}).put(std::int32_t{0}).put(std::int32_t{0}).put(std::int32_t{0});
  const std::string int_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
  test::expect_error(parse_ply(int_header + negative.str()), StatusCode::ParseError,
                     "ply: byte " + std::to_string(int_header.size() + 36) + ": negative list length -3");
}

TEST(PlyReader, AsciiDataErrorsNameTheLine) {
  // Header: 9 lines, so the vertices are lines 10-12 and the face line 13.
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), StatusCode::ParseError,
                     "ply: line 13: face index 3 out of range [0, 3)");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), StatusCode::ParseError,
                     "ply: line 13: face index -1 out of range [0, 3)");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "ply: line 11: non-finite coordinate 'nan'");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "ply: line 12: non-finite coordinate '-inf'");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n2 0 1     \n"), StatusCode::ParseError,
                     "ply: line 13: face with 2 corners");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"),
                     StatusCode::ParseError, "ply: line 14: unexpected data '3' after the last element");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0 0\n0 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "ply: line 11: unexpected value '0' at the end of a 'vertex' record");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n          \n"), StatusCode::ParseError,
                     "ply: line 13: unexpected end of file in element 'face' (0 of 1 records)");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0\n" + std::string(30, ' ')), StatusCode::ParseError,
                     "ply: line 11: missing value for property 'z'");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1,5 0 0\n0 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "ply: line 11: invalid number '1,5'");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "ply: line 11: coordinate '1e999' out of range");
  test::expect_error(parse_ply(kAsciiTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"), StatusCode::ParseError,
                     "ply: line 13: invalid face index '1.5'");
}

TEST(PlyReader, RandomBytesAreRejected) {
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes(static_cast<std::size_t>(1 + trial * 7), '\0');
    for (char& c : bytes) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      c = static_cast<char>(state >> 56);
    }
    // With and without a plausible magic, so the header parser is exercised.
    for (const std::string& input : {bytes, "ply\n" + bytes, "ply\nformat binary_little_endian 1.0\n" + bytes}) {
      const Result<TriangleMesh> mesh = parse_ply(input);
      EXPECT_FALSE(mesh.ok()) << trial;
      if (!mesh.ok()) {
        EXPECT_TRUE(mesh.status().code() == StatusCode::ParseError ||
                    mesh.status().code() == StatusCode::UnsupportedFormat)
            << mesh.status().message();
      }
    }
  }
}

}  // namespace
}  // namespace nmc
