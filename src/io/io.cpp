// SPDX-License-Identifier: MIT
// io.cpp — the public facade of nmc/io.h: format detection, size limits,
// exception containment (no exception crosses the API) and path prefixes on
// messages. The format work is in {ply,obj,off}_{reader,writer}.cpp.
#include "nmc/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "io/mesh_formats.h"
#include "io/mesh_invariant.h"
#include "io/text_cursor.h"

namespace nmc {
namespace {

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::Ply: return "ply";
    case MeshFormat::Obj: return "obj";
    case MeshFormat::Off: return "off";
  }
  return "mesh";
}

Status too_large(std::uint64_t size) {
  return resource_limit("input of " + std::to_string(size) + " bytes exceeds the limit of " +
                        std::to_string(detail::kMaxInputBytes) + " bytes");
}

// Reads a whole file into memory. Reads until EOF rather than trusting
// st_size, so pipes and files that change size are handled too.
Status read_file(const std::string& path, std::vector<std::uint8_t>& out) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return io_error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      ::close(fd);
      return io_error(path + ": cannot read: is a directory");
    }
    if (static_cast<std::uint64_t>(st.st_size) > detail::kMaxInputBytes) {
      ::close(fd);
      return too_large(static_cast<std::uint64_t>(st.st_size)).with_prefix(path);
    }
    // +1 so that the read that reports EOF needs no reallocation.
    out.resize(static_cast<std::size_t>(st.st_size) + 1);
  }
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::size_t size = 0;
  for (;;) {
    if (size == out.size()) out.resize(size + (size / 2 > kChunk ? size / 2 : kChunk));
    const ssize_t n = ::read(fd, out.data() + size, out.size() - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error_number = errno;
      ::close(fd);
      return io_error(path + ": cannot read: " + std::strerror(error_number));
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
    if (size > detail::kMaxInputBytes) {
      ::close(fd);
      return too_large(size).with_prefix(path);
    }
  }
  ::close(fd);
  out.resize(size);
  return ok_status();
}

Status check_writable(const TriangleMesh& mesh) {
  if (!detail::satisfies_reader_invariant(mesh)) {
    return invalid_mesh("cannot serialize a mesh with an index out of range or a non-finite coordinate");
  }
  return ok_status();
}

}  // namespace

Result<MeshFormat> mesh_format_from_path(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  std::string extension;  // as written, e.g. ".PLY"; empty when there is none
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) extension = path.substr(dot);
  std::string lower = extension;
  for (char& c : lower) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  if (lower == ".ply") return MeshFormat::Ply;
  if (lower == ".obj") return MeshFormat::Obj;
  if (lower == ".off") return MeshFormat::Off;
  return unsupported_format("unknown mesh extension '" + extension + "' (expected .ply, .obj or .off)");
}

Result<TriangleMesh> parse_mesh(std::span<const std::uint8_t> bytes, MeshFormat format) {
  if (bytes.size() > detail::kMaxInputBytes) return too_large(bytes.size());
  if (bytes.empty()) return parse_error(std::string(format_name(format)) + ": empty file");
  try {
    switch (format) {
      case MeshFormat::Ply: return detail::parse_ply(bytes);
      case MeshFormat::Obj: return detail::parse_obj(bytes);
      case MeshFormat::Off: return detail::parse_off(bytes);
    }
    return internal_error("unknown MeshFormat value");
  } catch (const std::bad_alloc&) {
    return resource_limit(std::string(format_name(format)) + ": out of memory while parsing");
  } catch (...) {
    return internal_error(std::string(format_name(format)) + ": unexpected exception while parsing");
  }
}

Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path) {
  std::vector<std::uint8_t> bytes;
  try {
    NMC_RETURN_IF_ERROR(read_file(path, bytes));
  } catch (const std::bad_alloc&) {
    return resource_limit(path + ": out of memory reading the file");
  }
  return bytes;
}

Result<TriangleMesh> read_mesh(const std::string& path) {
  const Result<MeshFormat> format_or = mesh_format_from_path(path);
  if (!format_or.ok()) return format_or.status().with_prefix(path);
  const MeshFormat format = *format_or;
  try {
    std::vector<std::uint8_t> bytes;
    NMC_RETURN_IF_ERROR(read_file(path, bytes));
    Result<TriangleMesh> mesh = parse_mesh(bytes, format);
    if (!mesh.ok()) return mesh.status().with_prefix(path);
    return mesh;
  } catch (const std::bad_alloc&) {
    return resource_limit(path + ": out of memory while reading");
  } catch (...) {
    return internal_error(path + ": unexpected exception while reading");
  }
}

Result<std::string> serialize_mesh(const TriangleMesh& mesh, MeshFormat format, const WriteOptions& options) {
  NMC_RETURN_IF_ERROR(check_writable(mesh));
  try {
    switch (format) {
      case MeshFormat::Ply: return detail::serialize_ply(mesh, options.ascii);
      case MeshFormat::Obj: return detail::serialize_obj(mesh);
      case MeshFormat::Off: return detail::serialize_off(mesh);
    }
    return internal_error("unknown MeshFormat value");
  } catch (const std::bad_alloc&) {
    return resource_limit("out of memory while serializing the mesh");
  } catch (...) {
    return internal_error("unexpected exception while serializing the mesh");
  }
}

Status write_mesh(const std::string& path, const TriangleMesh& mesh, const WriteOptions& options) {
  Result<MeshFormat> format = mesh_format_from_path(path);
  if (!format.ok()) return format.status().with_prefix(path);
  NMC_ASSIGN_OR_RETURN(const std::string bytes, serialize_mesh(mesh, *format, options));
  try {
    return write_file_atomic(path, std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  } catch (const std::bad_alloc&) {
    return resource_limit("cannot write " + path + ": out of memory");
  }
}

}  // namespace nmc
