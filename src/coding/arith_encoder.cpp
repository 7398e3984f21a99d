// Adaptive binary range encoder.
//
// This work is based on: Witten, Neal, Cleary, "Arithmetic Coding for Data
// Compression" (1987); LZMA's range coder (Pavlov).
#include "coding/arith_encoder.h"

namespace nmc::detail {

void ArithEncoder::shift_low() {
  ++shifts_;
  if (static_cast<std::uint32_t>(low_) < 0xff000000u || (low_ >> 32) != 0) {
    const auto carry = static_cast<std::uint8_t>(low_ >> 32);
    std::uint8_t temp = cache_;
    do {
      if (first_) first_ = false;  // trap 3: the implicit leading 0 (never carries)
      else out_.push_back(static_cast<std::uint8_t>(temp + carry));
      temp = 0xff;
    } while (--cache_size_ != 0);
    cache_ = static_cast<std::uint8_t>(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00ffffffu) << 8;
}

std::vector<std::uint8_t> ArithEncoder::finish() {
  const std::uint64_t needed = bytes_needed();
  for (int i = 0; i < 5; ++i) shift_low();
  // The flush writes exactly bytes_needed() bytes (as the trap-4 count says).
  if (out_.size() > needed) out_.resize(needed);
  while (!out_.empty() && out_.back() == 0) out_.pop_back();
  return std::move(out_);
}

}  // namespace nmc::detail
