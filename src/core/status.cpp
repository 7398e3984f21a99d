#include "nmc/status.h"

namespace nmc {

const char* status_code_name(StatusCode code) {
  switch (code) {
    case StatusCode::Ok: return "ok";
    case StatusCode::InvalidArgument: return "invalid argument";
    case StatusCode::ParseError: return "parse error";
    case StatusCode::UnsupportedFormat: return "unsupported format";
    case StatusCode::UnsupportedVersion: return "unsupported version";
    case StatusCode::CorruptStream: return "corrupt stream";
    case StatusCode::InvalidMesh: return "invalid mesh";
    case StatusCode::IoError: return "i/o error";
    case StatusCode::ResourceLimit: return "resource limit";
    case StatusCode::Internal: return "internal error";
  }
  return "unknown";
}

}  // namespace nmc
