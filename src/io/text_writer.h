// SPDX-License-Identifier: MIT
// text_writer.h — number formatting for the text writers (OBJ, OFF, ascii
// PLY). std::to_chars gives the shortest decimal that reads back to the same
// double, independent of the locale, so text round trips are bit-exact.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>

namespace nmc::detail {

inline void append_double(std::string& out, double value) {
  char buffer[32];  // the shortest form of any double takes at most 24 chars
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

inline void append_uint(std::string& out, std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

}  // namespace nmc::detail
