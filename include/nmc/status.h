// nmc/status.h — error reporting for every nmc entry point.
//
// No exception crosses the public API. Functions that can fail on bad data
// (files, bitstreams, options, unsuitable meshes) return a Status, or a
// Result<T> that holds either a value or a non-OK Status. Messages say where
// the problem is, e.g. "off: line 12: face index 57 out of range [0, 40)".
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace nmc {

enum class StatusCode {
  Ok = 0,
  InvalidArgument,     // an option or argument out of range
  ParseError,          // a file that cannot be parsed (truncated, malformed)
  UnsupportedFormat,   // an unknown extension or an unsupported variant of a format
  UnsupportedVersion,  // a bitstream version this build does not read
  CorruptStream,       // a bitstream whose header or counts are inconsistent
  InvalidMesh,         // a mesh unsuitable for the operation (e.g. non-manifold)
  IoError,             // cannot open, read or write a file
  ResourceLimit,       // a request beyond the limits (memory, counts)
  Internal,            // a bug: should never be seen
};

// A short lower-case name of the code, e.g. "parse error".
const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok_status() { return {}; }

  bool ok() const { return code_ == StatusCode::Ok; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // Returns a copy whose message is "<prefix>: <message>" (adds context).
  Status with_prefix(const std::string& prefix) const { return ok() ? *this : Status(code_, prefix + ": " + message_); }

 private:
  StatusCode code_ = StatusCode::Ok;
  std::string message_;
};

inline Status ok_status() { return {}; }
inline Status invalid_argument(std::string m) { return {StatusCode::InvalidArgument, std::move(m)}; }
inline Status parse_error(std::string m) { return {StatusCode::ParseError, std::move(m)}; }
inline Status unsupported_format(std::string m) { return {StatusCode::UnsupportedFormat, std::move(m)}; }
inline Status invalid_mesh(std::string m) { return {StatusCode::InvalidMesh, std::move(m)}; }
inline Status io_error(std::string m) { return {StatusCode::IoError, std::move(m)}; }
inline Status resource_limit(std::string m) { return {StatusCode::ResourceLimit, std::move(m)}; }
inline Status internal_error(std::string m) { return {StatusCode::Internal, std::move(m)}; }

// Either a T or a non-OK Status (std::expected is C++23).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}        // NOLINT: implicit by design
  Result(Status status) : data_(std::move(status)) {  // NOLINT: implicit by design
    assert(!std::get<Status>(data_).ok() && "Result built from an OK status");
  }

  bool ok() const { return std::holds_alternative<T>(data_); }
  Status status() const { return ok() ? Status() : std::get<Status>(data_); }

  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace nmc

#define NMC_CONCAT_INNER_(a, b) a##b
#define NMC_CONCAT_(a, b) NMC_CONCAT_INNER_(a, b)

// Returns the Status of `expr` from the enclosing function if it is not OK.
#define NMC_RETURN_IF_ERROR(expr)              \
  do {                                         \
    ::nmc::Status nmc_status_ = (expr);        \
    if (!nmc_status_.ok()) return nmc_status_; \
  } while (0)

// Evaluates `expr` (a Result<T>); on error returns its Status, otherwise
// moves the value into `lhs` (a declaration or an lvalue).
#define NMC_ASSIGN_OR_RETURN(lhs, expr) NMC_ASSIGN_OR_RETURN_IMPL_(NMC_CONCAT_(nmc_result_, __LINE__), lhs, expr)
#define NMC_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return tmp.status();              \
  lhs = std::move(tmp).value()
