// SPDX-License-Identifier: MIT
// truncation_test.cpp — every prefix of a small valid file, in each format,
// parses without crashing; whatever it returns is either an error or a mesh
// that satisfies the reader invariant.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "io/mesh_invariant.h"
#include "nmc/io.h"

namespace nmc {
namespace {

// Parses every prefix of `text`; returns how many prefixes gave a mesh.
std::size_t sweep(const std::string& text, MeshFormat format) {
  std::size_t accepted = 0;
  for (std::size_t length = 0; length <= text.size(); ++length) {
    const Result<TriangleMesh> mesh = parse_mesh({reinterpret_cast<const std::uint8_t*>(text.data()), length}, format);
    if (!mesh.ok()) {
      EXPECT_NE(mesh.status().code(), StatusCode::Internal) << length << ": " << mesh.status().message();
      EXPECT_FALSE(mesh.status().message().empty()) << length;
      continue;
    }
    ++accepted;
    EXPECT_TRUE(detail::satisfies_reader_invariant(*mesh)) << "prefix length " << length;
  }
  return accepted;
}

TriangleMesh small_mesh() {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1.25, 0, 0}, {0, 1, 0.5}, {0.1, 0.2, -3}};
  mesh.triangles = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}};
  return mesh;
}

TEST(Truncation, BinaryPlyAcceptsOnlyTheWholeFile) {
  const Result<std::string> bytes = serialize_mesh(small_mesh(), MeshFormat::Ply);
  ASSERT_TRUE(bytes.ok());
  // Binary records have exact sizes: any shorter prefix is an error.
  EXPECT_EQ(sweep(*bytes, MeshFormat::Ply), 1u);
}

TEST(Truncation, BinaryPlyWithSkippedLists) {
  std::string text =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty list uchar uchar extra\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element tail 1\nproperty list int short data\nend_header\n";
  for (int v = 0; v < 3; ++v) {
    text.append(12, '\0');  // x y z = 0
    text += '\x02';
    text += "ab";
  }
  text += '\x03';
  for (char i : {'\0', '\x01', '\x02'}) {
    text += i;
    text.append(3, '\0');
  }
  text += std::string("\x01\0\0\0\x07\0", 6);
  EXPECT_EQ(sweep(text, MeshFormat::Ply), 1u);
}

TEST(Truncation, AsciiPly) {
  WriteOptions options;
  options.ascii = true;
  const Result<std::string> bytes = serialize_mesh(small_mesh(), MeshFormat::Ply, options);
  ASSERT_TRUE(bytes.ok());
  // Only the whole file and the file without its final newline parse: any
  // other prefix cuts a record short (every index has one digit).
  EXPECT_EQ(sweep(*bytes, MeshFormat::Ply), 2u);
}

TEST(Truncation, Obj) {
  const Result<std::string> bytes = serialize_mesh(small_mesh(), MeshFormat::Obj);
  ASSERT_TRUE(bytes.ok());
  // OBJ has no counts: every prefix that ends at a record boundary (or inside
  // a number) can be valid. At least the whole file must be.
  const std::size_t accepted = sweep(*bytes, MeshFormat::Obj);
  EXPECT_GE(accepted, 2u);
  EXPECT_LT(accepted, bytes->size());
}

TEST(Truncation, Off) {
  const Result<std::string> bytes = serialize_mesh(small_mesh(), MeshFormat::Off);
  ASSERT_TRUE(bytes.ok());
  // As for ascii PLY: the whole file, and without its final newline.
  EXPECT_EQ(sweep(*bytes, MeshFormat::Off), 2u);
}

}  // namespace
}  // namespace nmc
