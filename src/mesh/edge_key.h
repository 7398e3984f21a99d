// Edge keys for hash maps and sorted edge lists. A directed edge a -> b is
// one 64-bit word with a in the high half (so keys sort by a, then b); an
// undirected edge is the directed key from its smaller endpoint.
#pragma once

#include <algorithm>
#include <cstdint>

namespace nmc {

constexpr std::uint64_t directed_edge_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; }

constexpr std::uint64_t undirected_edge_key(std::uint32_t a, std::uint32_t b) {
  return directed_edge_key(std::min(a, b), std::max(a, b));
}

}  // namespace nmc
