// Adaptive binary range decoder (see arith_shared.h for the traps). Safe on
// untrusted bytes: past the end it reads zeros and sets exhausted().
#pragma once

#include <cstdint>
#include <span>

#include "coding/arith_shared.h"

namespace nmc::detail {

class ArithDecoder {
 public:
  // `complete`: the bytes are the whole stream, so reading zeros past the
  // end is legitimate (the encoder drops trailing zeros); otherwise they are
  // a prefix and symbols past it are flagged (exhausted()).
  ArithDecoder(std::span<const std::uint8_t> bytes, bool complete) : bytes_(bytes), complete_(complete) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next_byte();
  }

  int decode(BitModel& model) {
    // The coder state is worked on in locals and stored once: a store to the
    // model may alias the members (same type), which would otherwise force
    // reloads on the critical path. Normalizing before the model update is
    // equivalent (they are independent).
    std::uint32_t range = range_, code = code_;
    const std::uint32_t bound = (range >> kProbBits) * model.p0;
    int bit;
    if (code < bound) {
      range = bound;
      bit = 0;
    } else {
      code -= bound;
      range -= bound;
      bit = 1;
    }
    while (range < kTopValue) {
      range <<= 8;
      code = (code << 8) | next_byte();
    }
    range_ = range;
    code_ = code;
    model.update(bit);
    return bit;
  }
  int decode_bypass() {
    range_ >>= 1;
    int bit = 0;
    if (code_ >= range_) {
      code_ -= range_;
      bit = 1;
    }
    normalize();
    return bit;
  }
  std::uint32_t decode_bits(int count) {
    std::uint32_t v = 0;
    for (int i = 0; i < count; ++i) v = (v << 1) | static_cast<std::uint32_t>(decode_bypass());
    return v;
  }

  // True once the decoder needed a byte beyond the input: the symbol just
  // decoded (and every later one) is not backed by data (trap 4).
  bool exhausted() const { return !complete_ && position_ > bytes_.size(); }
  // Bytes of input the decoded symbols rely on (at most the input size).
  std::uint64_t bytes_used() const { return position_ < bytes_.size() ? position_ : bytes_.size(); }
  std::uint64_t position() const { return position_; }

 private:
  std::uint32_t next_byte() {
    const std::uint64_t p = position_++;
    return p < bytes_.size() ? bytes_[p] : 0u;
  }
  void normalize() {
    while (range_ < kTopValue) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
  }

  std::span<const std::uint8_t> bytes_;
  bool complete_ = false;
  std::uint64_t position_ = 0;
  std::uint32_t code_ = 0;
  std::uint32_t range_ = 0xffffffffu;
};

}  // namespace nmc::detail
