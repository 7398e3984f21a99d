// nmc/io.h — reading and writing triangle meshes: PLY, OBJ, OFF.
//
// Readers are safe on untrusted bytes: every error is a Status whose message
// names the format and where the problem is (a line for text, a byte offset
// for binary), e.g. "off: line 12: face index 57 out of range [0, 40)".
// Nothing is allocated beyond what the input's size can justify: a header
// that declares more elements than the remaining bytes can hold is rejected
// before any allocation.
//
// What each reader accepts:
// - PLY: ascii, binary_little_endian and binary_big_endian 1.0. The vertex
//   element must have x, y, z (any scalar type; float and double as usual);
//   other vertex properties are skipped. The face element needs a list
//   property named vertex_indices or vertex_index (count type uchar/char/
//   ushort/short/uint/int, index type any integer type). Other elements and
//   properties are skipped. Polygons are fan-triangulated.
// - OBJ: `v x y z [w]` and `f a b c ...` with `a`, `a/t`, `a//n`, `a/t/n`
//   and negative (relative) indices; polygons fan-triangulated; every other
//   record (vn, vt, g, o, s, usemtl, mtllib, l, p, comments) is ignored.
// - OFF: "OFF" then "V F E", V vertex lines, F face lines "n i1 .. in"
//   (fan-triangulated; trailing colour values ignored); '#' comments and blank
//   lines allowed anywhere.
// Rejected by every reader: empty input, truncation, counts that disagree with
// the contents, indices out of range, NaN or infinite coordinates, faces with
// fewer than three corners.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc {

enum class MeshFormat { Ply, Obj, Off };

// The format named by a path's extension (case-insensitive .ply/.obj/.off),
// or UnsupportedFormat.
Result<MeshFormat> mesh_format_from_path(const std::string& path);

// Parses a whole file held in memory. Safe to call on untrusted input.
Result<TriangleMesh> parse_mesh(std::span<const std::uint8_t> bytes, MeshFormat format);

// Reads and parses a file; the format comes from the extension. IoError when
// the file cannot be read; the message starts with the path.
Result<TriangleMesh> read_mesh(const std::string& path);

struct WriteOptions {
  bool ascii = false;  // PLY only: ASCII instead of binary little-endian
};

// Serializes a mesh. Coordinates in text formats are written as the shortest
// decimal that reads back to the same double, so text round trips are exact.
Result<std::string> serialize_mesh(const TriangleMesh& mesh, MeshFormat format,
                                   const WriteOptions& options = {});

// Writes a mesh to `path` (format from the extension) atomically: a temporary
// file in the same directory, then a rename. On failure no file is left and
// an existing `path` is untouched.
Status write_mesh(const std::string& path, const TriangleMesh& mesh,
                  const WriteOptions& options = {});

// The atomic write underneath write_mesh, for any bytes.
Status write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace nmc
