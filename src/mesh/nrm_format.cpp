// .nrm reader and writer (layout: docs/FORMAT.md). Little-endian throughout.
#include "mesh/nrm_format.h"

#include <bit>
#include <cmath>
#include <cstring>

namespace nmc {
namespace {

static_assert(std::endian::native == std::endian::little, "the .nrm code assumes a little-endian host");

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }
  template <typename T>
  bool get(T& value) {
    if (remaining() < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  const std::uint8_t* take(std::size_t n) {
    const std::uint8_t* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

Status corrupt(const Reader& r, const std::string& what) {
  return {StatusCode::CorruptStream, "nrm: byte " + std::to_string(r.position()) + ": " + what};
}

}  // namespace

bool looks_like_nrm(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), kNrmMagic, 4) == 0;
}

std::string serialize_nrm(const SemiRegularSurface& surface) {
  const SemiRegularMesh& mesh = surface.mesh;
  std::string out;
  out.append(kNrmMagic, 4);
  put<std::uint16_t>(out, kNrmVersion);
  put<std::uint16_t>(out, 0);  // flags, reserved
  put<std::uint64_t>(out, surface.source_vertices);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(mesh.num_base_vertices()));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(mesh.num_faces(0)));
  put<std::uint8_t>(out, static_cast<std::uint8_t>(mesh.depth()));
  for (std::uint32_t f = 0; f < mesh.num_faces(0); ++f)
    for (std::uint32_t v : mesh.corners(0, f)) put<std::uint32_t>(out, v);
  const std::vector<bool> flags = mesh.split_flags();
  put<std::uint64_t>(out, flags.size());
  std::uint8_t byte = 0;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (flags[i]) byte = static_cast<std::uint8_t>(byte | (1u << (i % 8)));
    if (i % 8 == 7) {
      put(out, byte);
      byte = 0;
    }
  }
  if (flags.size() % 8 != 0) put(out, byte);
  for (const Vec3d& p : surface.positions) {
    put(out, p.x);
    put(out, p.y);
    put(out, p.z);
  }
  return out;
}

Result<SemiRegularSurface> parse_nrm(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  if (!looks_like_nrm(bytes)) return Status(StatusCode::UnsupportedFormat, "nrm: not an .nrm file (bad magic)");
  r.take(4);
  std::uint16_t version = 0, flags_word = 0;
  std::uint64_t source_vertices = 0;
  std::uint32_t num_base_vertices = 0, num_base_faces = 0;
  std::uint8_t depth = 0;
  if (!r.get(version) || !r.get(flags_word) || !r.get(source_vertices) || !r.get(num_base_vertices) ||
      !r.get(num_base_faces) || !r.get(depth))
    return corrupt(r, "truncated header");
  if (version != kNrmVersion)
    return Status(StatusCode::UnsupportedVersion, "nrm: version " + std::to_string(version) + " (this build reads 1)");
  if (depth >= kMaxLevels) return corrupt(r, "depth " + std::to_string(depth) + " out of range [0, 15]");
  if (num_base_faces == 0) return corrupt(r, "no base face");
  if (num_base_faces > r.remaining() / 12)
    return corrupt(r, std::to_string(num_base_faces) + " base faces exceed the file");
  TriangleMesh base;
  base.triangles.resize(num_base_faces);
  for (Triangle& t : base.triangles)
    for (std::uint32_t& v : t) {
      r.get(v);
      if (v >= num_base_vertices)
        return corrupt(
            r, "base index " + std::to_string(v) + " out of range [0, " + std::to_string(num_base_vertices) + ")");
    }
  std::uint64_t num_flags = 0;
  if (!r.get(num_flags)) return corrupt(r, "truncated split flags");
  if (num_flags > std::uint64_t{r.remaining()} * 8)
    return corrupt(r, std::to_string(num_flags) + " split flags exceed the file");
  std::vector<bool> flags(num_flags);
  const std::uint8_t* packed = r.take((num_flags + 7) / 8);
  for (std::size_t i = 0; i < num_flags; ++i) flags[i] = (packed[i / 8] >> (i % 8)) & 1u;
  // Positions of the base vertices come first; bound the base size by the
  // bytes left before building anything.
  if (num_base_vertices > r.remaining() / 24)
    return corrupt(r, std::to_string(num_base_vertices) + " base vertices exceed the file");
  base.positions.resize(num_base_vertices);
  Result<SemiRegularMesh> mesh = SemiRegularMesh::from_split_flags(base, flags, depth);
  if (!mesh.ok()) return Status(StatusCode::CorruptStream, "nrm: hierarchy: " + mesh.status().message());
  SemiRegularSurface surface;
  surface.source_vertices = source_vertices;
  surface.mesh = std::move(mesh).value();
  const std::size_t n = surface.mesh.num_vertices();
  if (r.remaining() != n * 24)
    return corrupt(r, std::to_string(r.remaining()) + " bytes of positions for " + std::to_string(n) +
                          " vertices (expected " + std::to_string(n * 24) + ")");
  surface.positions.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    Vec3d& p = surface.positions[v];
    r.get(p.x);
    r.get(p.y);
    r.get(p.z);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return corrupt(r, "vertex " + std::to_string(v) + " has a non-finite coordinate");
  }
  return surface;
}

}  // namespace nmc
