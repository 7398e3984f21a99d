// SPDX-License-Identifier: MIT
// shared_meshes_test.cpp — every mesh of ../shared/data/meshes reads with the
// V and F of MANIFEST.md, satisfies the reader invariant, and has the
// manifest's bounding-box diagonal; one mesh also round-trips through
// binary PLY bit-exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/mesh_invariant.h"
#include "nmc/io.h"
#include "support/test_support.h"

namespace nmc {
namespace {

struct ManifestRow {
  const char* file;
  std::size_t vertices;
  std::size_t faces;
  double bbox_diag;  // of the referenced vertices, printed to 6 significant digits
};

// Hard-coded from ../shared/data/meshes/MANIFEST.md.
const ManifestRow kManifest[] = {
    {"fertility.off", 4494, 9000, 256.653},   {"max-planck-5k.off", 5272, 10540, 460.951},
    {"fandisk.off", 6475, 12946, 7.61559},    {"rocker-arm.off", 10044, 20088, 1.165},
    {"dinosaur.off", 14000, 27996, 156.16},   {"skull.off", 20002, 40000, 32.1081},
    {"bunny.off", 35947, 69451, 0.250247},    {"armadillo-43k.off", 43243, 86482, 1.51164},
    {"horse.off", 48485, 96966, 0.253041},    {"feline.off", 49864, 99732, 1.88782},
    {"nefertiti.off", 49971, 99938, 658.055}, {"venus.off", 50002, 100000, 1.5648},
    {"ogre.off", 62194, 124008, 45.7785},     {"igea.off", 134345, 268686, 0.156399},
};

double referenced_diagonal(const TriangleMesh& mesh) {
  std::vector<bool> used(mesh.positions.size(), false);
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t i : t) used[i] = true;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3d lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!used[v]) continue;
    for (int axis = 0; axis < 3; ++axis) {
      lo[axis] = std::min(lo[axis], mesh.positions[v][axis]);
      hi[axis] = std::max(hi[axis], mesh.positions[v][axis]);
    }
  }
  return norm(hi - lo);
}

TEST(SharedMeshes, CountsAndDiagonalsMatchTheManifest) {
  NMC_REQUIRE_SHARED_MESHES();
  for (const ManifestRow& row : kManifest) {
    SCOPED_TRACE(row.file);
    const auto start = std::chrono::steady_clock::now();
    const Result<TriangleMesh> mesh = read_mesh(test::shared_mesh_path(row.file));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(mesh.ok()) << mesh.status().message();
    EXPECT_EQ(mesh->positions.size(), row.vertices);
    EXPECT_EQ(mesh->triangles.size(), row.faces);
    EXPECT_TRUE(detail::satisfies_reader_invariant(*mesh));
    // 6 significant digits in the manifest: relative error <= 5e-6.
    EXPECT_NEAR(referenced_diagonal(*mesh), row.bbox_diag, 5e-6 * row.bbox_diag);
    if (std::string(row.file) == "igea.off") RecordProperty("igea_read_seconds", std::to_string(seconds));
  }
}

TEST(SharedMeshes, BinaryPlyRoundTripIsBitExact) {
  NMC_REQUIRE_SHARED_MESHES();
  const Result<TriangleMesh> mesh = read_mesh(test::shared_mesh_path("fandisk.off"));
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  for (const bool ascii : {false, true}) {
    WriteOptions options;
    options.ascii = ascii;
    const Result<std::string> bytes = serialize_mesh(*mesh, MeshFormat::Ply, options);
    ASSERT_TRUE(bytes.ok());
    const Result<TriangleMesh> back =
        parse_mesh({reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size()}, MeshFormat::Ply);
    ASSERT_TRUE(back.ok()) << back.status().message();
    ASSERT_EQ(back->positions.size(), mesh->positions.size());
    std::size_t mismatches = 0;
    for (std::size_t v = 0; v < mesh->positions.size(); ++v) {
      for (int axis = 0; axis < 3; ++axis) {
        mismatches += std::bit_cast<std::uint64_t>(back->positions[v][axis]) !=
                      std::bit_cast<std::uint64_t>(mesh->positions[v][axis]);
      }
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_TRUE(back->triangles == mesh->triangles);
  }
}

}  // namespace
}  // namespace nmc
