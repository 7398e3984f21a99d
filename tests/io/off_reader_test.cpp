// SPDX-License-Identifier: MIT
// off_reader_test.cpp — the OFF reader: comments, polygons, colours, header
// layouts, and each malformed case with its StatusCode and line.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "nmc/io.h"
#include "support/test_support.h"

namespace nmc {
namespace {

Result<TriangleMesh> parse_off(const std::string& s) {
  return parse_mesh({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}, MeshFormat::Off);
}

const std::string kTriangle = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TEST(OffReader, CommentsPolygonsAndColours) {
  const Result<TriangleMesh> mesh = read_mesh(test::test_data_dir() + "/io/pyramid.off");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 5u);
  EXPECT_EQ(mesh->positions[4], (Vec3d{0.5, 0.5, 1}));
  // The quad "4 0 3 2 1" becomes (0 3 2), (0 2 1); then the four sides.
  ASSERT_EQ(mesh->triangles.size(), 6u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{0, 3, 2}));
  EXPECT_EQ(mesh->triangles[1], (Triangle{0, 2, 1}));
  EXPECT_EQ(mesh->triangles[2], (Triangle{0, 1, 4}));
  EXPECT_EQ(mesh->triangles[3], (Triangle{1, 2, 4}));
  EXPECT_EQ(mesh->triangles[5], (Triangle{3, 0, 4}));
}

TEST(OffReader, CountsOnTheHeaderLineCrLfAndNoFinalNewline) {
  const Result<TriangleMesh> mesh = parse_off("OFF 3 1\r\n0 0 0\r\n1.5 -2 3e2\r\n0 1 0\r\n3 2 1 0");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 3u);
  EXPECT_EQ(mesh->positions[1], (Vec3d{1.5, -2, 300}));
  ASSERT_EQ(mesh->triangles.size(), 1u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{2, 1, 0}));
}

TEST(OffReader, EmptyMeshIsValid) {
  const Result<TriangleMesh> mesh = parse_off("OFF\n0 0 0\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  EXPECT_EQ(mesh->positions.size(), 0u);
  EXPECT_EQ(mesh->triangles.size(), 0u);
}

TEST(OffReader, Errors) {
  test::expect_error(parse_off(""), StatusCode::ParseError, "empty");
  test::expect_error(parse_off("# nothing\n\n"), StatusCode::ParseError, "off: empty file");
  test::expect_error(parse_off("PLY\n3 1 0\n"), StatusCode::ParseError, "off: line 1: missing 'OFF' header");
  test::expect_error(parse_off("COFF\n3 1 0\n"), StatusCode::UnsupportedFormat,
                     "off: line 1: unsupported OFF variant 'COFF'");
  test::expect_error(parse_off("OFF\n"), StatusCode::ParseError, "missing counts");
  test::expect_error(parse_off("OFF\n3\n"), StatusCode::ParseError, "off: line 2: missing counts");
  test::expect_error(parse_off("OFF\n3 1 0 7\n"), StatusCode::ParseError, "off: line 2: unexpected value '7'");
  test::expect_error(parse_off("OFF\n-3 1 0\n"), StatusCode::ParseError, "off: line 2: invalid count '-3'");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n"), StatusCode::ParseError, "off: line 2: counts 3 vertices");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n# a comment long enough for the size check\n"),
                     StatusCode::ParseError, "unexpected end of file after 2 of 3 vertices");
  test::expect_error(parse_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n# a comment for the size check\n"),
                     StatusCode::ParseError, "unexpected end of file after 1 of 2 faces");
  test::expect_error(parse_off(kTriangle + "3 0 1 2\n"), StatusCode::ParseError,
                     "off: line 7: unexpected data '3' after the declared 3 vertices and 1 faces");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 57\n"), StatusCode::ParseError,
                     "off: line 6: face index 57 out of range [0, 3)");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), StatusCode::ParseError,
                     "off: line 6: face index -1 out of range [0, 3)");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "off: line 4: non-finite coordinate 'nan'");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\ninf 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "off: line 5: non-finite coordinate 'inf'");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1    \n"), StatusCode::ParseError,
                     "off: line 6: face with 2 corners");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0 0\n0 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "off: line 4: unexpected value '0' after the 3 vertex coordinates");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2 \n"), StatusCode::ParseError,
                     "off: line 4: vertex has fewer than 3 coordinates");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"), StatusCode::ParseError,
                     "off: line 6: face has 3 indices, its count says 4");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1.5x 0 0\n0 1 0\n3 0 1 2\n"), StatusCode::ParseError,
                     "off: line 4: invalid coordinate '1.5x'");
  test::expect_error(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 red\n"), StatusCode::ParseError,
                     "off: line 6: unexpected value 'red' after the face indices");
}

TEST(OffReader, HugeDeclaredCountsFailFastBeforeAllocating) {
  std::string text = "OFF\n4000000000 1 0\n";
  text.resize(100, ' ');  // a 100-byte file
  const auto start = std::chrono::steady_clock::now();
  test::expect_error(parse_off(text), StatusCode::ParseError, "off: line 2: counts 4000000000 vertices");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.5);  // rejected from the header alone
  test::expect_error(parse_off("OFF\n18446744073709551615 18446744073709551615 0\n"), StatusCode::ParseError, "line 2");
  test::expect_error(parse_off("OFF\n99999999999999999999 1 0\n"), StatusCode::ParseError, "line 2: invalid count");
}

}  // namespace
}  // namespace nmc
