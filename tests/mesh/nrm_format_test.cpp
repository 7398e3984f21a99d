// .nrm round trip, and rejection of damaged files at every truncation.
#include "mesh/nrm_format.h"

#include <gtest/gtest.h>

#include "support/semi_regular_families.h"

namespace nmc {
namespace {

SemiRegularSurface sample_surface(const TriangleMesh& base, int levels, double fraction) {
  SemiRegularSurface s;
  s.mesh = test::refine(base, levels, fraction, 3);
  s.positions = test::displaced_positions(s.mesh, base, 0.05, 4);
  s.source_vertices = 12345;
  return s;
}

std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(NrmFormat, RoundTripIsExact) {
  for (const auto& family : test::base_families()) {
    SemiRegularSurface s = sample_surface(family.base, 3, 0.4);
    std::string bytes = serialize_nrm(s);
    Result<SemiRegularSurface> back = parse_nrm(as_bytes(bytes));
    ASSERT_TRUE(back.ok()) << family.name << ": " << back.status().message();
    EXPECT_EQ(back->source_vertices, 12345u);
    EXPECT_EQ(back->mesh.split_flags(), s.mesh.split_flags()) << family.name;
    EXPECT_TRUE(back->positions == s.positions) << family.name;  // bit-exact doubles
    EXPECT_EQ(serialize_nrm(*back), bytes) << family.name;
  }
}

TEST(NrmFormat, EveryTruncationIsRejected) {
  SemiRegularSurface s = sample_surface(make_icosahedron(), 2, 0.5);
  std::string bytes = serialize_nrm(s);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    Result<SemiRegularSurface> r = parse_nrm(as_bytes(bytes.substr(0, n)));
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes";
  }
  EXPECT_FALSE(parse_nrm(as_bytes(bytes + "x")).ok());  // trailing garbage
}

TEST(NrmFormat, CorruptionsNeverCrash) {
  SemiRegularSurface s = sample_surface(make_torus(8, 4), 2, 0.5);
  const std::string bytes = serialize_nrm(s);
  test::TestRng rng(1);
  int rejected = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string damaged = bytes;
    // Damage the structural part (header, base, flags), where it matters.
    std::size_t at = rng.next() % std::min<std::size_t>(damaged.size(), 700);
    damaged[at] = static_cast<char>(rng.next());
    Result<SemiRegularSurface> r = parse_nrm(as_bytes(damaged));
    if (!r.ok()) {
      ++rejected;
      continue;
    }
    EXPECT_EQ(r->positions.size(), r->mesh.num_vertices());
  }
  EXPECT_GT(rejected, 100);
}

TEST(NrmFormat, BadMagicAndVersion) {
  std::string bytes = serialize_nrm(sample_surface(make_icosahedron(), 1, 1.0));
  std::string bad = bytes;
  bad[0] = 'X';
  EXPECT_EQ(parse_nrm(as_bytes(bad)).status().code(), StatusCode::UnsupportedFormat);
  bad = bytes;
  bad[4] = 9;
  EXPECT_EQ(parse_nrm(as_bytes(bad)).status().code(), StatusCode::UnsupportedVersion);
}

}  // namespace
}  // namespace nmc
