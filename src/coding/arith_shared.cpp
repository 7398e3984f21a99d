// Statistics helper of the range coder (not part of the bitstream).
#include "coding/arith_shared.h"

#include <cmath>

namespace nmc::detail {

std::uint32_t bit_cost_fixed(const BitModel& model, int bit) {
  const double p = (bit ? static_cast<double>(kProbOne - model.p0) : static_cast<double>(model.p0)) / kProbOne;
  return static_cast<std::uint32_t>(-std::log2(p) * 65536.0 + 0.5);
}

}  // namespace nmc::detail
