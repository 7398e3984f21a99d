// Base-mesh connectivity encoder (scheme in connectivity_shared.h).
#pragma once

#include <cstdint>
#include <vector>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc::detail {

struct EncodedConnectivity {
  std::vector<std::uint8_t> bytes;
  // The base exactly as the decoder will rebuild it: faces in decoding
  // order, corners rotated as decoded, vertices numbered as decoded.
  TriangleMesh decoded;                   // positions left empty
  std::vector<std::uint32_t> to_decoded;  // input vertex -> decoded vertex
};

// \pre base is an oriented 2-manifold as SemiRegularMesh::from_base accepts.
// ResourceLimit beyond kMaxBaseVertices / kMaxBaseFaces.
Result<EncodedConnectivity> encode_connectivity(const TriangleMesh& base);

}  // namespace nmc::detail
