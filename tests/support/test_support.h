// Helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nmc/mesh.h"
#include "nmc/status.h"

namespace nmc::test {

// The directory ../shared/data/meshes next to the repository ("" if absent).
std::string shared_meshes_dir();

// Full path of a shared mesh, or "" when ../shared is absent.
std::string shared_mesh_path(const std::string& file_name);

std::string test_data_dir();
std::string cli_path();

// A fresh, empty temporary directory for this test (removed at exit is not
// guaranteed; it lives under the system temp dir).
std::string make_temp_dir();

// A string's bytes, for the in-memory parsers.
inline std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// A reader's failure: the expected code and a message containing `substring`.
void expect_error(const Result<TriangleMesh>& result, StatusCode code, const std::string& substring);

std::vector<std::uint8_t> read_file_bytes(const std::string& path);
void write_file_bytes(const std::string& path, const std::string& bytes);

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};
// Runs a shell command line, capturing stdout and stderr.
CommandResult run_command(const std::string& command_line);

}  // namespace nmc::test

// Skips the current test, with a clear message, when ../shared is absent.
#define NMC_REQUIRE_SHARED_MESHES()                                                     \
  do {                                                                                  \
    if (::nmc::test::shared_meshes_dir().empty())                                       \
      GTEST_SKIP() << "../shared/data/meshes is absent: skipping the shared-mesh test"; \
  } while (0)
