// End-to-end test of `nmc rd`: the rate–distortion curves of the generated
// molecule (rd.csv, rd.svg, the JSON report), the Draco peer when its
// binaries are installed, and the usual exit codes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_support.h"
#include "support/test_support.h"

namespace nmc {
namespace {

using test::nmc_cmd;
using test::run_command;
namespace fs = std::filesystem;

bool tool_on_path(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct CsvRow {
  std::string codec;
  long long bytes = 0;
  double bpv = 0, psnr_db = 0;
};

// rd.csv, split into rows; fails the test on a malformed line.
std::vector<CsvRow> parse_csv(const std::string& text, std::string& header) {
  std::istringstream in(text);
  std::getline(in, header);
  std::vector<CsvRow> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    EXPECT_EQ(fields.size(), 7u) << line;
    if (fields.size() != 7) continue;
    rows.push_back({fields[0], std::stoll(fields[1]), std::stod(fields[2]), std::stod(fields[3])});
  }
  return rows;
}

// The whole pipeline on a small molecule (about 5K vertices). The flatness
// is the old 1e-3 (2e-4 gives this molecule up to 10x the vertices, for no
// gain: end_to_end_test.cpp) and the base size is forced (23, as in
// end_to_end_test.cpp: 2 remeshes instead of 6) so that it stays short under
// the sanitizers. The metric's samples set the monotonicity tolerance: near
// full rate the curve is flat, and the sampling noise is what remains.
// Measured (5534745, Butterfly, against 400K samples): at 20K samples the
// prefix of 7,587 bytes read 69.504 dB against 69.326, and the curve seemed
// to drop 0.11 dB to 10,116 bytes while it rises 0.11; at 100K samples the
// four points from 5,058 bytes are within 0.04 dB of their 400K values.
// Hence 100K samples and a tolerance of 0.1 dB, twice that noise and more.
TEST(CliRd, SlowMoleculeCurvesAreMonotoneAndPlotted) {
  const std::string dir = test::make_temp_dir();
  const std::string mesh = dir + "/m.ply", out = dir + "/rd";
  ASSERT_EQ(run_command(nmc_cmd("generate molecule -q --resolution 32 -o " + mesh)).exit_code, 0);
  test::CommandResult r = run_command(nmc_cmd("rd " + mesh + " -o " + out +
                                              " --json --quiet --metric-samples 100000 --flatness 0.001 --peers draco"
                                              " --base-vertices 23"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json report = nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(report.is_discarded()) << r.out;
  const long long vertices = report["input_vertices"].get<long long>();
  EXPECT_GT(vertices, 1000);
  EXPECT_TRUE(report["remesh"]["psnr_db"].is_number());
  EXPECT_EQ(report["remesh"]["base_choice"], "coding");  // rd's default
  EXPECT_EQ(report["csv"].get<std::string>(), out + "/rd.csv");

  std::string header;
  const std::vector<CsvRow> rows = parse_csv(read_text(out + "/rd.csv"), header);
  EXPECT_EQ(header, "codec,bytes,bpv,psnr_db,rms_rel,max_rel,seconds");
  EXPECT_EQ(rows.size(), report["rows"].size());
  std::map<std::string, std::vector<CsvRow>> by_codec;
  for (const CsvRow& row : rows) {
    by_codec[row.codec].push_back(row);
    // The rate is 8 · bytes / referenced vertices, for every codec.
    EXPECT_NEAR(row.bpv, 8.0 * static_cast<double>(row.bytes) / static_cast<double>(vertices), 1e-4 * row.bpv)
        << row.codec << " " << row.bytes;
  }
  for (const char* codec : {"nmc-butterfly", "nmc-loop"}) {
    SCOPED_TRACE(codec);
    const std::vector<CsvRow>& curve = by_codec[codec];
    EXPECT_GE(curve.size(), 5u);
    // An embedded stream: a longer prefix never decodes to a worse mesh.
    for (std::size_t i = 1; i < curve.size(); ++i) {
      EXPECT_GT(curve[i].bytes, curve[i - 1].bytes);
      EXPECT_GE(curve[i].psnr_db, curve[i - 1].psnr_db - 0.1)
          << "PSNR drops between " << curve[i - 1].bytes << " and " << curve[i].bytes << " bytes";
    }
  }
  ASSERT_FALSE(by_codec["nmc-butterfly"].empty());
  EXPECT_GT(by_codec["nmc-butterfly"].back().psnr_db, 40.0);
  EXPECT_TRUE(by_codec.count("nmc-parametric") == 0) << "not asked for";

  if (tool_on_path("gnuplot")) {
    const std::string svg = read_text(out + "/rd.svg");
    EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.find("<svg") != std::string::npos) << svg.substr(0, 200);
    EXPECT_EQ(report["svg"].get<std::string>(), out + "/rd.svg");
  } else {
    EXPECT_TRUE(report["svg"].is_null());
  }
  // Only rd.csv and rd.svg are left: no temporary file.
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "rd.csv" || name == "rd.svg") << name;
  }

  if (!tool_on_path("draco_encoder") || !tool_on_path("draco_decoder"))
    GTEST_SKIP() << "draco_encoder is not on PATH: the draco rows are not checked";
  const std::vector<CsvRow>& draco = by_codec["draco"];
  EXPECT_EQ(draco.size(), 11u) << "one row per qp 6..16";
  for (std::size_t i = 1; i < draco.size(); ++i) EXPECT_GT(draco[i].bytes, draco[i - 1].bytes);
  if (!draco.empty()) {
    EXPECT_GT(draco.back().psnr_db, draco.front().psnr_db);
  }
}

TEST(CliRd, ErrorsUseTheUsualExitCodes) {
  const std::string dir = test::make_temp_dir();
  const std::string mesh = dir + "/ico.ply";
  ASSERT_EQ(run_command(nmc_cmd("generate icosphere -q -o " + mesh)).exit_code, 0);
  // Unreadable input.
  test::CommandResult r = run_command(nmc_cmd("rd -q " + dir + "/absent.ply -o " + dir + "/out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nmc: error:"), std::string::npos);
  // An output directory that cannot be created: checked before any work.
  test::write_file_bytes(dir + "/file", "x");
  r = run_command(nmc_cmd("rd -q " + mesh + " -o " + dir + "/file/sub"));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  // Usage errors.
  EXPECT_EQ(run_command(nmc_cmd("rd -q " + mesh + " -o " + dir + "/out --peers jpeg")).exit_code, 1);
  EXPECT_EQ(run_command(nmc_cmd("rd -q " + mesh + " -o " + dir + "/out --transform haar")).exit_code, 1);
  EXPECT_EQ(run_command(nmc_cmd("rd -q " + mesh + " -o " + dir + "/out --metric-samples 10")).exit_code, 1);
  EXPECT_FALSE(fs::exists(dir + "/file/sub"));
}

}  // namespace
}  // namespace nmc
