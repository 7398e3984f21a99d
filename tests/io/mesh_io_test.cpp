// SPDX-License-Identifier: MIT
// mesh_io_test.cpp — writers and the public facade: exact round trips for
// every format, format detection, atomic writes, and path-prefixed errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "nmc/io.h"
#include "support/test_support.h"

namespace nmc {
namespace {
namespace fs = std::filesystem;

// Coordinates that stress shortest round-trip printing: non-terminating
// binary fractions, extremes, a subnormal, a negative zero.
TriangleMesh tricky_mesh() {
  TriangleMesh mesh;
  mesh.positions = {
      {0.1, 1.0 / 3.0, -2.0 / 7.0},
      {5e-324, -0.0, std::numeric_limits<double>::max()},
      {std::numeric_limits<double>::min(), -1e-300, 123456789.123456789},
      {3.141592653589793, -2.718281828459045, 1e22},
      {0, 0, 0},  // unreferenced: must survive too
  };
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {3, 2, 1}, {1, 0, 3}};
  return mesh;
}

// Bit-exact comparison, so -0.0 vs 0.0 and subnormals count.
void expect_bit_exact(const TriangleMesh& expected, const TriangleMesh& actual) {
  ASSERT_EQ(expected.positions.size(), actual.positions.size());
  for (std::size_t v = 0; v < expected.positions.size(); ++v) {
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(expected.positions[v][axis]),
                std::bit_cast<std::uint64_t>(actual.positions[v][axis]))
          << "vertex " << v << " axis " << axis << ": expected " << expected.positions[v][axis] << ", got "
          << actual.positions[v][axis];
    }
  }
  ASSERT_EQ(expected.triangles.size(), actual.triangles.size());
  for (std::size_t f = 0; f < expected.triangles.size(); ++f)
    EXPECT_EQ(expected.triangles[f], actual.triangles[f]) << f;
}

struct FormatCase {
  MeshFormat format;
  bool ascii;
  const char* extension;
};
const FormatCase kFormats[] = {
    {MeshFormat::Ply, false, ".ply"},
    {MeshFormat::Ply, true, ".ply"},
    {MeshFormat::Obj, false, ".obj"},
    {MeshFormat::Off, false, ".off"},
};

TEST(MeshIo, SerializeParseRoundTripIsBitExactForEveryFormat) {
  const TriangleMesh mesh = tricky_mesh();
  for (const FormatCase& c : kFormats) {
    WriteOptions options;
    options.ascii = c.ascii;
    const Result<std::string> bytes = serialize_mesh(mesh, c.format, options);
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    const Result<TriangleMesh> back = parse_mesh(test::as_bytes(*bytes), c.format);
    ASSERT_TRUE(back.ok()) << c.extension << (c.ascii ? " ascii" : "") << ": " << back.status().message();
    SCOPED_TRACE(std::string(c.extension) + (c.ascii ? " ascii" : ""));
    expect_bit_exact(mesh, *back);
    // Writing the read mesh again gives the same bytes (a fixed point).
    const Result<std::string> again = serialize_mesh(*back, c.format, options);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*bytes, *again);
  }
}

TEST(MeshIo, WriteReadRoundTripThroughFiles) {
  const std::string dir = test::make_temp_dir();
  const TriangleMesh mesh = tricky_mesh();
  for (const FormatCase& c : kFormats) {
    const std::string path = dir + "/mesh" + (c.ascii ? "_ascii" : "") + c.extension;
    WriteOptions options;
    options.ascii = c.ascii;
    ASSERT_TRUE(write_mesh(path, mesh, options).ok());
    const Result<TriangleMesh> back = read_mesh(path);
    ASSERT_TRUE(back.ok()) << back.status().message();
    expect_bit_exact(mesh, *back);
  }
  // Only the four targets: no temporary left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 4);
  fs::remove_all(dir);
}

TEST(MeshIo, BinaryPlyLayout) {
  const TriangleMesh mesh = tricky_mesh();
  const Result<std::string> bytes = serialize_mesh(mesh, MeshFormat::Ply);
  ASSERT_TRUE(bytes.ok());
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by nmc\nelement vertex 5\n"
      "property double x\nproperty double y\nproperty double z\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes->substr(0, header.size()), header);
  // 24 bytes per vertex (3 doubles), 13 per face (uchar + 3 ints).
  EXPECT_EQ(bytes->size(), header.size() + 5 * 24 + 4 * 13);
  EXPECT_EQ(static_cast<unsigned char>((*bytes)[header.size() + 5 * 24]), 3u);
}

TEST(MeshIo, TextWritersUseShortestDecimals) {
  TriangleMesh mesh;
  mesh.positions = {{0.1, 1.5, -0.0}, {1e22, 5e-324, 2}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  const Result<std::string> off = serialize_mesh(mesh, MeshFormat::Off);
  ASSERT_TRUE(off.ok());
  EXPECT_EQ(*off, "OFF\n3 1 0\n0.1 1.5 -0\n1e+22 5e-324 2\n0 1 0\n3 0 1 2\n");
  const Result<std::string> obj = serialize_mesh(mesh, MeshFormat::Obj);
  ASSERT_TRUE(obj.ok());
  EXPECT_NE(obj->find("v 0.1 1.5 -0\nv 1e+22 5e-324 2\nv 0 1 0\nf 1 2 3\n"), std::string::npos) << *obj;
}

TEST(MeshIo, SerializeRejectsMeshesBreakingTheInvariant) {
  TriangleMesh bad_index;
  bad_index.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad_index.triangles = {{0, 1, 3}};
  TriangleMesh bad_coordinate = bad_index;
  bad_coordinate.triangles = {{0, 1, 2}};
  bad_coordinate.positions[1].y = std::numeric_limits<double>::quiet_NaN();
  for (const FormatCase& c : kFormats) {
    EXPECT_EQ(serialize_mesh(bad_index, c.format).status().code(), StatusCode::InvalidMesh);
    EXPECT_EQ(serialize_mesh(bad_coordinate, c.format).status().code(), StatusCode::InvalidMesh);
  }
}

TEST(MeshIo, FormatFromPath) {
  EXPECT_EQ(*mesh_format_from_path("a/b.ply"), MeshFormat::Ply);
  EXPECT_EQ(*mesh_format_from_path("B.PLY"), MeshFormat::Ply);
  EXPECT_EQ(*mesh_format_from_path("x.Obj"), MeshFormat::Obj);
  EXPECT_EQ(*mesh_format_from_path("/tmp/x.y.oFf"), MeshFormat::Off);
  const Result<MeshFormat> unknown = mesh_format_from_path("mesh.xyz");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), StatusCode::UnsupportedFormat);
  EXPECT_EQ(unknown.status().message(), "unknown mesh extension '.xyz' (expected .ply, .obj or .off)");
  EXPECT_EQ(mesh_format_from_path("no_extension").status().code(), StatusCode::UnsupportedFormat);
  EXPECT_EQ(mesh_format_from_path("dir.off/mesh").status().message(),
            "unknown mesh extension '' (expected .ply, .obj or .off)");
  EXPECT_EQ(mesh_format_from_path("mesh.off.bak").status().code(), StatusCode::UnsupportedFormat);
}

TEST(MeshIo, ReadErrorsStartWithThePath) {
  const std::string missing = "/nonexistent-nmc-dir/mesh.off";
  const Result<TriangleMesh> not_found = read_mesh(missing);
  ASSERT_FALSE(not_found.ok());
  EXPECT_EQ(not_found.status().code(), StatusCode::IoError);
  EXPECT_EQ(not_found.status().message().rfind(missing + ": cannot open: ", 0), 0u) << not_found.status().message();

  const std::string bad = test::test_data_dir() + "/io/bad_index.off";
  const Result<TriangleMesh> parse = read_mesh(bad);
  ASSERT_FALSE(parse.ok());
  EXPECT_EQ(parse.status().code(), StatusCode::ParseError);
  EXPECT_EQ(parse.status().message(), bad + ": off: line 6: face index 57 out of range [0, 3)");

  const Result<TriangleMesh> unknown = read_mesh("mesh.stl");
  EXPECT_EQ(unknown.status().code(), StatusCode::UnsupportedFormat);
  EXPECT_EQ(unknown.status().message().rfind("mesh.stl: unknown mesh extension '.stl'", 0), 0u);

  const std::string dir = test::make_temp_dir();
  fs::create_directory(dir + "/folder.off");
  const Result<TriangleMesh> directory = read_mesh(dir + "/folder.off");
  EXPECT_EQ(directory.status().code(), StatusCode::IoError);
  const std::string empty = dir + "/empty.ply";
  test::write_file_bytes(empty, "");
  const Result<TriangleMesh> empty_file = read_mesh(empty);
  EXPECT_EQ(empty_file.status().code(), StatusCode::ParseError);
  EXPECT_EQ(empty_file.status().message(), empty + ": ply: empty file");
  fs::remove_all(dir);
}

TEST(MeshIo, WriteToUnwritableDirectoryFailsAndLeavesNoFile) {
  const TriangleMesh mesh = tricky_mesh();
  const std::string missing_dir = "/nonexistent-nmc-dir/out.ply";
  const Status status = write_mesh(missing_dir, mesh);
  EXPECT_EQ(status.code(), StatusCode::IoError);
  EXPECT_EQ(status.message().rfind("cannot write " + missing_dir + ": ", 0), 0u) << status.message();
  EXPECT_NE(status.message().find("No such file or directory"), std::string::npos) << status.message();
  EXPECT_FALSE(fs::exists(missing_dir));

  // A read-only directory (meaningless for root, who may write anyway).
  if (::geteuid() != 0) {
    const std::string dir = test::make_temp_dir();
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    const Status denied = write_mesh(dir + "/out.off", mesh);
    EXPECT_EQ(denied.code(), StatusCode::IoError);
    EXPECT_NE(denied.message().find("Permission denied"), std::string::npos) << denied.message();
    fs::permissions(dir, fs::perms::owner_all);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
    fs::remove_all(dir);
  }
}

TEST(MeshIo, WriteReplacesAnExistingFileAndFailureLeavesItUntouched) {
  const std::string dir = test::make_temp_dir();
  const std::string path = dir + "/mesh.off";
  test::write_file_bytes(path, "old contents that are not a mesh");
  const TriangleMesh mesh = tricky_mesh();
  ASSERT_TRUE(write_mesh(path, mesh).ok());
  const Result<TriangleMesh> back = read_mesh(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  expect_bit_exact(mesh, *back);

  // A failing write (invalid mesh; then a target that is a directory) keeps
  // the old file and leaves no temporary.
  TriangleMesh invalid = mesh;
  invalid.triangles.push_back({0, 1, 99});
  const auto before = test::read_file_bytes(path);
  EXPECT_EQ(write_mesh(path, invalid).code(), StatusCode::InvalidMesh);
  EXPECT_EQ(test::read_file_bytes(path), before);
  fs::create_directory(dir + "/sub.ply");
  const Status onto_directory = write_mesh(dir + "/sub.ply", mesh);
  EXPECT_EQ(onto_directory.code(), StatusCode::IoError);
  EXPECT_EQ(onto_directory.message().rfind("cannot write " + dir + "/sub.ply: ", 0), 0u) << onto_directory.message();
  EXPECT_TRUE(fs::is_directory(dir + "/sub.ply"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // mesh.off, sub.ply

  const Status unknown = write_mesh(dir + "/mesh.stl", mesh);
  EXPECT_EQ(unknown.code(), StatusCode::UnsupportedFormat);
  EXPECT_FALSE(fs::exists(dir + "/mesh.stl"));
  fs::remove_all(dir);
}

TEST(MeshIo, WriteFileAtomicWritesExactBytes) {
  const std::string dir = test::make_temp_dir();
  const std::string path = dir + "/blob.bin";
  std::string payload;
  for (int i = 0; i < 100000; ++i) payload += static_cast<char>(i * 31);
  ASSERT_TRUE(write_file_atomic(path, test::as_bytes(payload)).ok());
  const auto bytes = test::read_file_bytes(path);
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), payload);
  ASSERT_TRUE(write_file_atomic(path, {}).ok());
  EXPECT_EQ(fs::file_size(path), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace nmc
