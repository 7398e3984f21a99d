// Adaptive binary range encoder (see arith_shared.h for the traps).
#pragma once

#include <cstdint>
#include <vector>

#include "coding/arith_shared.h"

namespace nmc::detail {

class ArithEncoder {
 public:
  ArithEncoder() = default;

  void encode(BitModel& model, int bit) {
    const std::uint32_t bound = (range_ >> kProbBits) * model.p0;
    if (bit == 0) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    model.update(bit);
    normalize();
  }
  // A bit with probability 1/2 and no model.
  void encode_bypass(int bit) {
    range_ >>= 1;
    if (bit) low_ += range_;
    normalize();
  }
  // `count` <= 32 low bits of `value`, most significant first.
  void encode_bits(std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) encode_bypass(static_cast<int>((value >> i) & 1u));
  }

  // Bytes a decoder needs to decode every symbol coded so far (trap 4).
  std::uint64_t bytes_needed() const { return shifts_ + 4; }

  // Flushes and returns the bytes (the coder is then spent). Trailing zero
  // bytes are dropped: the decoder pads with zeros (trap 5).
  std::vector<std::uint8_t> finish();

 private:
  void normalize() {
    while (range_ < kTopValue) {
      range_ <<= 8;
      shift_low();
    }
  }
  void shift_low();

  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xffffffffu;
  std::uint8_t cache_ = 0;
  std::uint64_t cache_size_ = 1;
  std::uint64_t shifts_ = 0;
  bool first_ = true;  // the first output byte is the implicit 0 (trap 3)
  std::vector<std::uint8_t> out_;
};

}  // namespace nmc::detail
