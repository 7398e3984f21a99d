// The adaptive binary range coder: round trips and coded size against the
// empirical entropy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "coding/arith_decoder.h"
#include "coding/arith_encoder.h"
#include "support/semi_regular_families.h"

namespace nmc::detail {
namespace {

std::vector<int> random_bits(std::size_t n, double p_one, std::uint64_t seed) {
  test::TestRng rng(seed);
  std::vector<int> bits(n);
  for (int& b : bits) b = rng.uniform() < p_one ? 1 : 0;
  return bits;
}

std::vector<std::uint8_t> encode_bits(const std::vector<int>& bits, int contexts) {
  ArithEncoder enc;
  std::vector<BitModel> models(static_cast<std::size_t>(contexts));
  for (std::size_t i = 0; i < bits.size(); ++i) enc.encode(models[i % models.size()], bits[i]);
  return enc.finish();
}

std::vector<int> decode_bits(const std::vector<std::uint8_t>& bytes, std::size_t n, int contexts) {
  ArithDecoder dec(bytes, true);
  std::vector<BitModel> models(static_cast<std::size_t>(contexts));
  std::vector<int> bits(n);
  for (std::size_t i = 0; i < n; ++i) bits[i] = dec.decode(models[i % models.size()]);
  return bits;
}

double entropy_bits(const std::vector<int>& bits) {
  double ones = 0;
  for (int b : bits) ones += b;
  const double n = static_cast<double>(bits.size()), p = ones / n;
  if (p == 0 || p == 1) return 0;
  return n * (-p * std::log2(p) - (1 - p) * std::log2(1 - p));
}

TEST(ArithCoder, RoundTripsUniformSkewedAndSingleSymbol) {
  for (double p : {0.5, 0.1, 0.01, 0.0, 1.0}) {
    const std::vector<int> bits = random_bits(20000, p, 7);
    const std::vector<std::uint8_t> bytes = encode_bits(bits, 3);
    EXPECT_EQ(decode_bits(bytes, bits.size(), 3), bits) << "p = " << p;
  }
}

TEST(ArithCoder, EmptyStreamIsEmpty) {
  ArithEncoder enc;
  EXPECT_TRUE(enc.finish().empty());
  // An empty input decodes (as zeros padding) without reading out of bounds.
  std::vector<std::uint8_t> none;
  ArithDecoder dec(none, false);
  BitModel m;
  dec.decode(m);
  EXPECT_TRUE(dec.exhausted());
}

TEST(ArithCoder, BypassBitsRoundTrip) {
  ArithEncoder enc;
  BitModel m;
  for (std::uint32_t v = 0; v < 1000; ++v) {
    enc.encode_bits(v * 2654435761u, 32);
    enc.encode(m, static_cast<int>(v & 1));
  }
  const std::vector<std::uint8_t> bytes = enc.finish();
  ArithDecoder dec(bytes, true);
  BitModel d;
  for (std::uint32_t v = 0; v < 1000; ++v) {
    ASSERT_EQ(dec.decode_bits(32), v * 2654435761u);
    ASSERT_EQ(dec.decode(d), static_cast<int>(v & 1));
  }
}

// Coded size <= empirical (order-0) entropy + 1% + 32 bits on 1e5 symbols
// from a stationary source: the adaptive model's learning cost is about
// log2(n)/2 bits per context, well inside the margin.
TEST(ArithCoder, SizeWithinEntropyMargin) {
  for (double p : {0.5, 0.2, 0.05, 0.01}) {
    const std::vector<int> bits = random_bits(100000, p, 11);
    const double coded = 8.0 * static_cast<double>(encode_bits(bits, 1).size());
    const double h = entropy_bits(bits);
    EXPECT_LE(coded, h * 1.01 + 32) << "p = " << p << " entropy " << h;
  }
}

// The model update follows FORMAT.md section 2.3 to the bit: a reference
// written from its four steps (k counted to 1022, sigma clamped to [1, 9],
// s clamped after the step) agrees with BitModel::update on every state of
// long runs of skewed, balanced and constant bits, past the saturation.
TEST(ArithCoder, ModelUpdateFollowsTheFormat) {
  struct Reference {
    std::uint32_t s = 1u << 23;
    std::uint32_t k = 0;
    void update(int b) {
      const int log2k = static_cast<int>(std::floor(std::log2(static_cast<double>(k) + 2.0)));
      const int sigma = std::min(9, std::max(1, log2k));
      k = std::min(k + 1, 1022u);
      if (b == 0) s += ((1u << 24) - s) >> sigma;
      else s -= s >> sigma;
      s = std::clamp(s, 512u << 8, (65536u - 512u) << 8);
    }
  };
  for (double p : {0.5, 0.1, 0.001, 0.0, 1.0}) {
    const std::vector<int> bits = random_bits(3000, p, 7);
    BitModel model;
    Reference ref;
    for (std::size_t i = 0; i < bits.size(); ++i) {
      model.update(bits[i]);
      ref.update(bits[i]);
      ASSERT_EQ(model.state, ref.s) << "p = " << p << ", bit " << i;
      ASSERT_EQ(model.p0, ref.s >> 8) << "p = " << p << ", bit " << i;
    }
  }
}

// Trap 4 of arith_shared.h: a prefix of bytes_needed() bytes decodes every
// symbol coded so far, and the decoder flags exactly the symbols beyond.
TEST(ArithCoder, PrefixOfBytesNeededDecodesEarlierSymbols) {
  const std::vector<int> bits = random_bits(5000, 0.3, 3);
  ArithEncoder enc;
  BitModel model;
  std::vector<std::uint64_t> needed;
  for (int b : bits) {
    enc.encode(model, b);
    needed.push_back(enc.bytes_needed());
  }
  const std::vector<std::uint8_t> bytes = enc.finish();
  for (std::size_t cut : {std::size_t{4}, std::size_t{57}, std::size_t{300}, bytes.size() - 1}) {
    std::vector<std::uint8_t> prefix(bytes.begin(),
                                     bytes.begin() + static_cast<std::ptrdiff_t>(std::min(cut, bytes.size())));
    ArithDecoder dec(prefix, false);
    BitModel m;
    for (std::size_t i = 0; i < bits.size(); ++i) {
      const int b = dec.decode(m);
      if (dec.exhausted()) {
        EXPECT_GT(needed[i], cut) << "symbol " << i;
        break;
      }
      ASSERT_EQ(b, bits[i]) << "cut " << cut << " symbol " << i;
      ASSERT_LE(needed[i], cut);
    }
  }
}

}  // namespace
}  // namespace nmc::detail
