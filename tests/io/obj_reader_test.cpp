// SPDX-License-Identifier: MIT
// obj_reader_test.cpp — the OBJ reader: corner syntaxes, relative indices,
// fan triangulation, ignored records, and located errors.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "nmc/io.h"
#include "support/test_support.h"

namespace nmc {
namespace {

Result<TriangleMesh> parse_obj(const std::string& s) {
  return parse_mesh({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}, MeshFormat::Obj);
}

TEST(ObjReader, SlashesNegativeIndicesAndQuads) {
  const Result<TriangleMesh> mesh = read_mesh(test::test_data_dir() + "/io/square.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 5u);
  EXPECT_EQ(mesh->positions[2], (Vec3d{1, 1, 0}));  // the w of "v 1 1 0 1.0" is dropped
  EXPECT_EQ(mesh->positions[4], (Vec3d{0.5, 0.5, 1}));
  // The quad "1/1/1 2/2/1 3//1 4/1" -> fan (1 2 3), (1 3 4), 0-based; then
  // "-5 -4 -1" with 5 vertices defined -> (1 2 5).
  ASSERT_EQ(mesh->triangles.size(), 3u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(mesh->triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(mesh->triangles[2], (Triangle{0, 1, 4}));
}

TEST(ObjReader, IgnoredRecordsCommentsAndColours) {
  const Result<TriangleMesh> mesh = parse_obj(
      "# header comment\r\nmtllib a.mtl\r\nvt 0.5 0.5\r\nvn 0 0 1\r\nvp 0.1\r\n\r\no thing\r\ng group1 group2\r\n"
      "s 1\r\nusemtl m\r\nv 1 2 3 0.5 0.5 0.5\r\nv +4 -5e-1 6.25 # trailing comment\r\nv 7 8 9\r\n"
      "p 1\r\nl 1 2 3\r\nf 3 2 1\r\ncstype bezier\r\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->positions.size(), 3u);
  EXPECT_EQ(mesh->positions[0], (Vec3d{1, 2, 3}));
  EXPECT_EQ(mesh->positions[1], (Vec3d{4, -0.5, 6.25}));
  ASSERT_EQ(mesh->triangles.size(), 1u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{2, 1, 0}));
}

TEST(ObjReader, PentagonFanAndForwardReferences) {
  // Faces may name vertices defined further down; the file is checked whole.
  const Result<TriangleMesh> mesh = parse_obj("f 1 2 3 4 5\nv 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf -1 -2 -3\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->triangles.size(), 4u);
  EXPECT_EQ(mesh->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(mesh->triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(mesh->triangles[2], (Triangle{0, 3, 4}));
  EXPECT_EQ(mesh->triangles[3], (Triangle{4, 3, 2}));
}

TEST(ObjReader, Errors) {
  const std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  test::expect_error(parse_obj(""), StatusCode::ParseError, "empty");
  test::expect_error(parse_obj("# only a comment\n\n"), StatusCode::ParseError, "obj: no vertex ('v') records");
  test::expect_error(parse_obj(three + "f 0 1 2\n"), StatusCode::ParseError,
                     "obj: line 4: vertex index 0 is invalid (OBJ indices start at 1)");
  test::expect_error(parse_obj(three + "f 1 2 3\nf 1 2 4\nf 1 2 3\n"), StatusCode::ParseError,
                     "obj: line 5: vertex index 4 out of range [1, 3]");
  test::expect_error(parse_obj(three + "f -1 -2 -4\n"), StatusCode::ParseError,
                     "obj: line 4: relative vertex index -4 out of range (3 vertices defined so far)");
  test::expect_error(parse_obj(three + "f 1 2 99999999999999999999\n"), StatusCode::ParseError,
                     "obj: line 4: vertex index 99999999999999999999 out of range");
  test::expect_error(parse_obj(three + "f 1 2\n"), StatusCode::ParseError, "obj: line 4: face with 2 corners");
  test::expect_error(parse_obj(three + "f\n"), StatusCode::ParseError, "obj: line 4: face with 0 corners");
  test::expect_error(parse_obj(three + "f 1/1/1/1 2 3\n"), StatusCode::ParseError,
                     "obj: line 4: invalid face corner '1/1/1/1'");
  test::expect_error(parse_obj(three + "f 1/x 2 3\n"), StatusCode::ParseError,
                     "obj: line 4: invalid face corner '1/x'");
  test::expect_error(parse_obj(three + "f a 2 3\n"), StatusCode::ParseError, "obj: line 4: invalid face corner 'a'");
  test::expect_error(parse_obj("v 0 0 nan\n"), StatusCode::ParseError, "obj: line 1: non-finite vertex coordinate");
  test::expect_error(parse_obj("v 0 0 0\nv inf 0 0\n"), StatusCode::ParseError, "obj: line 2: non-finite");
  test::expect_error(parse_obj("v 0 0\n"), StatusCode::ParseError, "obj: line 1: 'v' record with 2 values");
  test::expect_error(parse_obj("v 0 0 0 1 2 3 4 5\n"), StatusCode::ParseError, "obj: line 1: too many values");
  test::expect_error(parse_obj("v 0 0 0x1\n"), StatusCode::ParseError, "obj: line 1: invalid coordinate '0x1'");
  test::expect_error(parse_obj("v 1e400 0 0\n"), StatusCode::ParseError,
                     "obj: line 1: coordinate '1e400' out of range");
  test::expect_error(parse_obj(three + "\x01\x02\x03 garbage\n"), StatusCode::ParseError,
                     "obj: line 4: unexpected record '\\x01\\x02\\x03'");
}

}  // namespace
}  // namespace nmc
