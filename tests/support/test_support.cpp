#include "support/test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace nmc::test {
namespace fs = std::filesystem;

std::string shared_meshes_dir() {
  fs::path dir = fs::path(NMC_SHARED_DIR) / "data" / "meshes";
  return fs::is_directory(dir) ? dir.string() : std::string();
}

std::string shared_mesh_path(const std::string& file_name) {
  std::string dir = shared_meshes_dir();
  return dir.empty() ? std::string() : (fs::path(dir) / file_name).string();
}

std::string test_data_dir() { return NMC_TEST_DATA_DIR; }
std::string cli_path() { return NMC_CLI_PATH; }

std::string make_temp_dir() {
  static std::atomic<int> counter{0};
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "nmc";
  fs::path dir = fs::temp_directory_path() /
                 ("nmc-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

CommandResult run_command(const std::string& command_line) {
  std::string dir = make_temp_dir();
  std::string out_path = dir + "/stdout", err_path = dir + "/stderr";
  std::string full = command_line + " >" + out_path + " 2>" + err_path;
  int raw = std::system(full.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  result.out = slurp(out_path);
  result.err = slurp(err_path);
  fs::remove_all(dir);
  return result;
}

void expect_error(const Result<TriangleMesh>& result, StatusCode code, const std::string& substring) {
  ASSERT_FALSE(result.ok()) << "expected an error containing '" << substring << "'";
  EXPECT_EQ(result.status().code(), code) << result.status().message();
  EXPECT_NE(result.status().message().find(substring), std::string::npos)
      << "message '" << result.status().message() << "' lacks '" << substring << "'";
}

}  // namespace nmc::test
