// Adaptive binary range coder: the parts encoder and decoder must agree on.
//
// This work is based on: Witten, Neal, Cleary, "Arithmetic Coding for Data
// Compression" (1987); the carry-propagating range coder of LZMA (Pavlov),
// whose byte-oriented layout this follows.
//
// READ ME FIRST — traps, each of which has bitten range coders before:
// 1. Probabilities are 16-bit (kProbBits) and are clamped to
//    [kMinProb, 2^16 - kMinProb] after every update, so a decision always
//    costs at least -log2(1 - 512/65536) = 0.0113 bits. The decoder relies on
//    this to bound the symbols per byte (708 <= kMaxSymbolsPerByte in
//    container_shared.h); never clamp differently on one side. The
//    adaptation rate starts fast (shift 1) and slows to 2^-9 as the model
//    sees bits (a count-based warm-up), which keeps a stationary source
//    within 1% of its entropy.
// 2. Carry: low is 33 bits wide; a carry out of bit 32 must ripple into the
//    cached byte and the run of pending 0xFF bytes (cache_size). Emitting a
//    byte before its carry is known corrupts the stream only for some inputs.
// 3. The first byte of the LZMA layout is always 0 (low + range < 2^32 before
//    the first shift); we do not emit it, and the decoder starts with 4
//    bytes. Both sides must agree.
// 4. Cut points. After a symbol, the encoder has made s shifts; the decoder,
//    after the same symbol, has read 4 + s bytes. A prefix of 4 + s bytes,
//    padded with zeros, always decodes that symbol (and every earlier one)
//    correctly: the padded value lies in [low, low + range) of that moment.
//    So the decoder treats a symbol as valid iff its read position stays
//    within the bytes present (ArithDecoder::exhausted()), and the encoder
//    reports 4 + s as the bytes needed (ArithEncoder::bytes_needed()).
// 5. Past the end the decoder reads zeros and sets a sticky flag; it never
//    reads out of bounds.
// 6. Both sides must call the model update in the same order with the same
//    context: a context choice may depend only on already-coded symbols.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

namespace nmc::detail {

inline constexpr int kProbBits = 16;
inline constexpr std::uint32_t kProbOne = 1u << kProbBits;
inline constexpr std::uint32_t kMinProb = 512;
inline constexpr int kMaxAdaptShift = 9;
// The count stops where the shift stops growing: floor(log2(count + 2))
// reaches kMaxAdaptShift at count = 2^kMaxAdaptShift - 2.
inline constexpr std::uint16_t kCountSaturated = (1u << kMaxAdaptShift) - 2;
inline constexpr std::uint32_t kTopValue = 1u << 24;

// The probability (in 1/65536) that the next bit is 0; adapts after each bit
// at rate 2^-shift, shift = floor(log2(count + 2)) clamped to [1, 9], count
// the bits seen before this one (kept only up to kCountSaturated).
// The state keeps 8 more bits than the coded probability p0, so that slow
// updates of small probabilities do not round to nothing.
struct BitModel {
  std::uint32_t state = (kProbOne / 2) << 8;
  std::uint16_t p0 = kProbOne / 2;
  std::uint16_t count = 0;
  // Per coded symbol on both sides: written so that a saturated model (most
  // of them, in a long stream) costs one predictable branch, and each
  // direction tests only the bound it can cross.
  void update(int bit) {
    int shift = kMaxAdaptShift;
    if (count < kCountSaturated) {
      shift = static_cast<int>(std::bit_width(static_cast<unsigned>(count) + 2u)) - 1;  // in [1, kMaxAdaptShift)
      ++count;
    }
    if (bit) {
      state -= state >> shift;
      if (state < kMinProb << 8) state = kMinProb << 8;
    } else {
      state += ((kProbOne << 8) - state) >> shift;
      if (state > (kProbOne - kMinProb) << 8) state = (kProbOne - kMinProb) << 8;
    }
    p0 = static_cast<std::uint16_t>(state >> 8);
  }
};

// Ideal code length of a bit under a model, in 1/65536 bit units (for
// statistics only; never part of the bitstream).
std::uint32_t bit_cost_fixed(const BitModel& model, int bit);

}  // namespace nmc::detail
