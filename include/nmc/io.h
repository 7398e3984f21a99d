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
//
// Details of the contract:
// - Text formats are line-oriented: one vertex or face per line (OBJ, OFF,
//   ascii PLY), so a line with too many values is an error rather than the
//   start of the next record. CRLF line ends are accepted. Numbers are parsed
//   with std::from_chars (locale independent); the whole token must parse,
//   a leading '+' is allowed, "nan"/"inf" and overflowing values are errors.
// - Empty input (zero bytes) is a ParseError in every format. A file that
//   explicitly declares no elements ("OFF\n0 0 0\n", a PLY with
//   "element vertex 0") is a valid empty mesh. A file with vertices and no
//   faces is valid (a mesh with no triangles). An OBJ needs at least one `v`.
// - PLY: a missing vertex element, or a face element without an integer
//   vertex_indices/vertex_index list, is a ParseError; an unknown format or a
//   version other than 1.0 is UnsupportedFormat. Binary data must end exactly
//   after the last element; ascii data may be followed only by whitespace.
// - OBJ: indices are 1-based; 0 is an error. Positive indices may refer to
//   vertices defined later in the file; negative ones are relative to the
//   vertices read so far. `v` takes 3 or 4 values (x y z [w]), or 6 or 7
//   with the common "x y z r g b" colour extension; only x y z are kept.
//   Unknown keywords are ignored, but a record that does not start with a
//   keyword (e.g. binary garbage) is an error.
// - OFF: the header keyword must be "OFF" (COFF, NOFF, ... are
//   UnsupportedFormat); the counts "V F [E]" may follow it on the same line;
//   E is ignored; a vertex line holds exactly 3 values; values after a face's
//   indices (its colour) are ignored but must be numeric; anything but
//   comments and whitespace after the last face is an error.
// - Vertex counts are limited to the 32-bit index range (ResourceLimit) and
//   inputs to 4 GiB (ResourceLimit). Out of memory is ResourceLimit.
// - Messages: "<fmt>: line N: ..." for text, "ply: byte N: ..." (offset from
//   the start of the file) for binary PLY data.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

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
// the file cannot be read; the message starts with the path. Every error
// message starts with the path, e.g. "<path>: off: line 12: ...".
Result<TriangleMesh> read_mesh(const std::string& path);

// Reads a whole file (any content, up to 4 GiB). IoError or ResourceLimit;
// messages start with the path.
Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path);

struct WriteOptions {
  bool ascii = false;  // PLY only: ASCII instead of binary little-endian
};

// Serializes a mesh. Coordinates in text formats are written as the shortest
// decimal that reads back to the same double, so text round trips are exact.
// PLY: binary_little_endian (or ascii with options.ascii) with double x, y, z
// and "list uchar int vertex_indices", so binary round trips are bit-exact.
// InvalidMesh if the mesh breaks the reader invariant (an index out of range
// or a non-finite coordinate): such a file could not be read back.
Result<std::string> serialize_mesh(const TriangleMesh& mesh, MeshFormat format, const WriteOptions& options = {});

// Writes a mesh to `path` (format from the extension) atomically: a temporary
// file in the same directory, then a rename. On failure no file is left and
// an existing `path` is untouched. Errors: UnsupportedFormat (extension),
// InvalidMesh (see serialize_mesh), IoError "cannot write <path>: <reason>".
Status write_mesh(const std::string& path, const TriangleMesh& mesh, const WriteOptions& options = {});

// The atomic write underneath write_mesh, for any bytes.
Status write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace nmc
