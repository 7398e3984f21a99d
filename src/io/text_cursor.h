// SPDX-License-Identifier: MIT
// text_cursor.h — line-by-line tokenizer shared by the OBJ, OFF and ascii PLY
// readers, and the locale-independent number parsing they all use.
//
// The readers are line-oriented on purpose: one record per line lets them
// report "<fmt>: line N: ..." and detect counts that disagree with the
// contents (an extra value on a line is an error, not the start of the next
// record).
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc::detail {

// Inputs larger than this are refused (ResourceLimit): every size computed
// from such a buffer then fits comfortably in 64 bits, and the index type
// (uint32) cannot be exhausted by a legitimate file anyway.
inline constexpr std::uint64_t kMaxInputBytes = std::uint64_t{4} << 30;

// Every ascii scalar needs at least one character and one separator, so a
// declared count is plausible only if count × kMinAsciiScalarBytes × scalars
// fits in the bytes left. This is what stops a 100-byte file from making us
// reserve space for four billion vertices.
inline constexpr std::uint64_t kMinAsciiScalarBytes = 2;

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// A printable, bounded rendering of a token for error messages: random input
// must not produce megabyte-long or binary messages.
inline std::string quote_token(std::string_view token) {
  constexpr std::size_t kMaxShown = 32;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (token.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

// Whole-token parses: a token with trailing garbage ("1.5x") fails. A leading
// '+' is accepted (some writers emit it; std::from_chars does not take it).
inline std::string_view strip_plus(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  return token;
}

enum class NumberParse { Ok, Invalid, OutOfRange };

template <typename Number>
inline NumberParse parse_number(std::string_view token, Number& out) {
  token = strip_plus(token);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  if (ec == std::errc::result_out_of_range) return NumberParse::OutOfRange;
  if (ec != std::errc() || ptr != end || token.empty()) return NumberParse::Invalid;
  return NumberParse::Ok;
}

inline NumberParse parse_double(std::string_view token, double& out) { return parse_number(token, out); }

template <typename Int>
inline NumberParse parse_integer(std::string_view token, Int& out) {
  return parse_number(token, out);
}

// a × b, or false when it does not fit in 64 bits.
inline bool checked_mul(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
  return !__builtin_mul_overflow(a, b, &out);
}
inline bool checked_add(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
  return !__builtin_add_overflow(a, b, &out);
}

// Walks a text buffer line by line. A line is the text up to '\n' (a trailing
// '\r' is whitespace, so CRLF files work). When `comment` is not '\0', it
// starts a comment that runs to the end of the line.
class TextCursor {
 public:
  TextCursor(std::span<const std::uint8_t> bytes, std::string_view format, char comment, std::size_t offset = 0,
             std::size_t first_line = 1)
      : data_(reinterpret_cast<const char*>(bytes.data())),
        size_(bytes.size()),
        next_(offset < bytes.size() ? offset : bytes.size()),
        line_(first_line - 1),
        format_(format),
        comment_(comment) {}

  // Moves to the next line that holds at least one token, skipping blank and
  // comment-only lines. Returns false at the end of the input.
  bool next_content_line() {
    while (next_ < size_) {
      advance_line();
      skip_blanks();
      if (tok_ != line_end_) return true;
    }
    tok_ = line_end_ = data_ + size_;
    return false;
  }

  // The next token on the current line, or an empty view at its end.
  std::string_view next_token() {
    skip_blanks();
    const char* begin = tok_;
    while (tok_ != line_end_ && !is_blank(*tok_)) ++tok_;
    return {begin, static_cast<std::size_t>(tok_ - begin)};
  }

  // True when no token is left on the current line.
  bool line_done() {
    skip_blanks();
    return tok_ == line_end_;
  }

  std::size_t line_number() const { return line_; }

  // Bytes from the start of the next line to the end of the input: what the
  // records still to be read must fit in.
  std::uint64_t remaining_bytes() const { return size_ - next_; }

  Status error(std::string_view what) const {
    return parse_error(std::string(format_) + ": line " + std::to_string(line_) + ": " + std::string(what));
  }

 private:
  void advance_line() {
    const char* begin = data_ + next_;
    const void* newline = std::memchr(begin, '\n', size_ - next_);
    const char* end = newline ? static_cast<const char*>(newline) : data_ + size_;
    next_ = static_cast<std::size_t>(end - data_) + (newline ? 1 : 0);
    ++line_;
    if (comment_ != '\0') {
      const void* hash = std::memchr(begin, comment_, static_cast<std::size_t>(end - begin));
      if (hash) end = static_cast<const char*>(hash);
    }
    tok_ = begin;
    line_end_ = end;
  }

  void skip_blanks() {
    while (tok_ != line_end_ && is_blank(*tok_)) ++tok_;
  }

  const char* data_;
  std::size_t size_;
  std::size_t next_;  // offset of the first byte of the next line
  std::size_t line_;  // 1-based number of the current line
  const char* tok_ = nullptr;
  const char* line_end_ = nullptr;
  std::string_view format_;
  char comment_;
};

// A polygon's corners, one at a time, as the fan (first, previous, current)
// of triangles that every reader makes of a face with more than 3 corners.
struct FanTriangulation {
  std::uint32_t first = 0, previous = 0;
  void add(std::uint64_t corner, std::uint32_t vertex, std::vector<Triangle>& triangles) {
    if (corner == 0) {
      first = vertex;
    } else if (corner >= 2) {
      triangles.push_back({first, previous, vertex});
    }
    previous = vertex;
  }
};

// The `corners` indices of a face on the cursor's line (OFF and ascii PLY),
// each in [0, n_vertices), appended to `triangles` as a fan.
inline Status read_face_indices(TextCursor& cursor, std::uint64_t corners, std::uint64_t n_vertices,
                                std::vector<Triangle>& triangles) {
  if (corners < 3) return cursor.error("face with " + std::to_string(corners) + " corners (at least 3 needed)");
  FanTriangulation fan;
  for (std::uint64_t c = 0; c < corners; ++c) {
    const std::string_view token = cursor.next_token();
    if (token.empty()) {
      return cursor.error("face has " + std::to_string(c) + " indices, its count says " + std::to_string(corners));
    }
    std::int64_t index = 0;
    const NumberParse parsed = parse_integer(token, index);
    if (parsed == NumberParse::Invalid) return cursor.error("invalid face index " + quote_token(token));
    if (parsed == NumberParse::OutOfRange || index < 0 || static_cast<std::uint64_t>(index) >= n_vertices) {
      return cursor.error("face index " + std::string(token.substr(0, 24)) + " out of range [0, " +
                          std::to_string(n_vertices) + ")");
    }
    fan.add(c, static_cast<std::uint32_t>(index), triangles);
  }
  return ok_status();
}

}  // namespace nmc::detail
