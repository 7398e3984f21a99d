// Base connectivity coder: exact round trip (up to the decoder's numbering)
// on every base family, and its size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include "coding/connectivity_decoder.h"
#include "coding/connectivity_encoder.h"
#include "support/semi_regular_families.h"

namespace nmc::detail {
namespace {

// A face as a rotation-normalized triple (orientation kept).
Triangle normalized(Triangle t) {
  while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
  return t;
}

TEST(Connectivity, RoundTripsEveryFamily) {
  for (const auto& family : test::base_families()) {
    const TriangleMesh& base = family.base;
    EncodedConnectivity enc = encode_connectivity(base).value();
    Result<TriangleMesh> dec = decode_connectivity(enc.bytes, static_cast<std::uint32_t>(base.positions.size()),
                                                   static_cast<std::uint32_t>(base.triangles.size()));
    ASSERT_TRUE(dec.ok()) << family.name << ": " << dec.status().message();
    EXPECT_EQ(dec->triangles, enc.decoded.triangles) << family.name;
    std::set<Triangle> expected, got;
    for (const Triangle& t : base.triangles)
      expected.insert(normalized({enc.to_decoded[t[0]], enc.to_decoded[t[1]], enc.to_decoded[t[2]]}));
    for (const Triangle& t : dec->triangles) got.insert(normalized(t));
    EXPECT_EQ(expected, got) << family.name;
    EXPECT_EQ(dec->triangles.size(), base.triangles.size()) << family.name;
  }
}

// At most 2.5 bits per base triangle on bases of the size a remesher
// produces (>= 100 faces): the molecule and a finer torus. Tiny bases pay
// the coder's flush (up to 4 bytes) and the per-vertex dummy flags, so they
// get 2.5 bits + 40 bits.
TEST(Connectivity, AtMostTwoAndAHalfBitsPerTriangle) {
  for (const auto& family : test::base_families()) {
    EncodedConnectivity enc = encode_connectivity(family.base).value();
    const double bits = 8.0 * static_cast<double>(enc.bytes.size());
    const double faces = static_cast<double>(family.base.triangles.size());
    EXPECT_LE(bits, 2.5 * faces + 40) << family.name << ": " << bits / faces << " bits per triangle";
    if (faces >= 100) {
      EXPECT_LE(bits, 2.5 * faces) << family.name;
    }
  }
  const TriangleMesh torus = make_torus(24, 12);
  EncodedConnectivity enc = encode_connectivity(torus).value();
  EXPECT_LE(8.0 * static_cast<double>(enc.bytes.size()), 2.5 * static_cast<double>(torus.triangles.size()));
}

TEST(Connectivity, TruncationAndCorruptionAreErrorsNotCrashes) {
  const TriangleMesh base = test::base_families()[6].base;  // the molecule
  EncodedConnectivity enc = encode_connectivity(base).value();
  const auto nv = static_cast<std::uint32_t>(base.positions.size()),
             nf = static_cast<std::uint32_t>(base.triangles.size());
  // The section is read as complete (zeros past its end are legitimate), so
  // a prefix either fails or, when the dropped bytes did not matter,
  // decodes to the same faces.
  for (std::size_t cut = 0; cut < enc.bytes.size(); ++cut) {
    std::vector<std::uint8_t> prefix(enc.bytes.begin(), enc.bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    Result<TriangleMesh> r = decode_connectivity(prefix, nv, nf);
    if (r.ok()) {
      EXPECT_EQ(r->triangles, enc.decoded.triangles) << "cut " << cut;
    }
  }
  test::TestRng rng(9);
  int located = 0;
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> bad = enc.bytes;
    bad[rng.next() % bad.size()] ^= static_cast<std::uint8_t>(1 + rng.next() % 255);
    Result<TriangleMesh> r = decode_connectivity(bad, nv, nf);
    if (r.ok()) {
      EXPECT_EQ(r->triangles.size(), nf);
      continue;
    }
    // Errors found while decoding faces say where: "face F, byte B of the
    // section", F at most the closed-mesh face total, B within the section.
    unsigned long face = 0, byte = 0;
    const std::string m = r.status().message();
    const std::size_t at = m.find("face ");
    if (at == std::string::npos || m.find("of the section") == std::string::npos) continue;  // a count check at the end
    ASSERT_EQ(std::sscanf(m.c_str() + at, "face %lu, byte %lu", &face, &byte), 2) << m;
    ++located;
    EXPECT_LE(face, 4ul * nf + 4) << m;
    EXPECT_LE(byte, bad.size()) << m;
  }
  EXPECT_GT(located, 100) << "corruptions reported with a face and byte";
}

}  // namespace
}  // namespace nmc::detail
