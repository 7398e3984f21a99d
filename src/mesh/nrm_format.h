// The .nrm file: a semi-regular mesh (base, split flags, positions), so that
// remeshing and encoding can run as separate steps. Normative layout in
// docs/FORMAT.md ("The .nrm remesh file").
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mesh/semi_regular_mesh.h"
#include "nmc/status.h"

namespace nmc {

struct SemiRegularSurface {
  SemiRegularMesh mesh;               // canonical
  std::vector<Vec3d> positions;       // one per vertex of `mesh`
  std::uint64_t source_vertices = 0;  // referenced vertices of the mesh it was remeshed from (0: unknown)
};

inline constexpr char kNrmMagic[4] = {'N', 'M', 'C', 'R'};
inline constexpr std::uint16_t kNrmVersion = 1;

// Serializes a surface whose mesh is canonical.
std::string serialize_nrm(const SemiRegularSurface& surface);

// Parses a .nrm file; safe on untrusted bytes (counts are checked against
// the bytes left before any allocation; the split flags must be closed).
Result<SemiRegularSurface> parse_nrm(std::span<const std::uint8_t> bytes);

// True when the bytes start with the .nrm magic.
bool looks_like_nrm(std::span<const std::uint8_t> bytes);

}  // namespace nmc
