// Reads and validates the .nmc header (docs/FORMAT.md §2.2). Safe on
// untrusted bytes.
#pragma once

#include <cstdint>
#include <span>

#include "coding/container_shared.h"
#include "nmc/status.h"

namespace nmc::detail {

struct ParsedHeader {
  NmcHeader header;
  std::size_t header_bytes = 0;  // where the connectivity section starts
};

// ParseError: not a .nmc stream; UnsupportedVersion: another major version;
// CorruptStream: truncated or out-of-range fields, or a stream longer than
// its declared end. A payload shorter than declared is accepted (the caller
// decodes the prefix).
Result<ParsedHeader> read_header(std::span<const std::uint8_t> bytes);

}  // namespace nmc::detail
