// Writes the .nmc header (docs/FORMAT.md §2.2).
#pragma once

#include <cstdint>
#include <vector>

#include "coding/container_shared.h"

namespace nmc::detail {

std::vector<std::uint8_t> write_header(const NmcHeader& header);

}  // namespace nmc::detail
