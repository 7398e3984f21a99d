// End-to-end tests of the nmc command line: conventions (help, exit codes,
// strict numbers, atomic outputs), `generate`, `info` (checked against
// ../shared/data/meshes/MANIFEST.md) and `metric`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "support/cli_support.h"
#include "support/test_support.h"

namespace nmc {
namespace {

using test::nmc_cmd;
using test::run_command;
using test::run_json;
namespace fs = std::filesystem;

TEST(Cli, HelpListsSubcommandsAndDefaults) {
  test::CommandResult r = run_command(nmc_cmd("--help"));
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"generate", "info", "metric", "Exit codes"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  r = run_command(nmc_cmd("metric --help"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("1000000"), std::string::npos) << "default of --samples shown";
  r = run_command(nmc_cmd("generate --help"));
  EXPECT_NE(r.out.find("64"), std::string::npos) << "default of --resolution shown";
}

TEST(Cli, UsageErrorsExitOne) {
  EXPECT_EQ(run_command(nmc_cmd("")).exit_code, 1);
  EXPECT_EQ(run_command(nmc_cmd("frobnicate")).exit_code, 1);
  EXPECT_EQ(run_command(nmc_cmd("info")).exit_code, 1);
  for (const char* bad : {"abc", "12x", "-5", "0", "1.5"}) {
    test::CommandResult r = run_command(nmc_cmd(std::string("metric a.ply b.ply --samples ") + bad));
    EXPECT_EQ(r.exit_code, 1) << "--samples " << bad;
    EXPECT_NE(r.err.find("nmc: error:"), std::string::npos);
  }
  EXPECT_EQ(run_command(nmc_cmd("generate molecule -o x.ply --resolution 3")).exit_code, 1);
  for (const char* bad : {"180", "-1", "abc"}) {
    test::CommandResult r = run_command(nmc_cmd(std::string("remesh a.ply -o b.nrm --feature-angle ") + bad));
    EXPECT_EQ(r.exit_code, 1) << "--feature-angle " << bad;
    EXPECT_NE(r.err.find("[0, 180)"), std::string::npos) << r.err;
  }
}

TEST(Cli, GenerateMoleculeIsDeterministicAndValid) {
  std::string dir = test::make_temp_dir();
  std::string a = dir + "/a.ply", b = dir + "/b.ply";
  ASSERT_EQ(run_command(nmc_cmd("generate molecule -q -o " + a)).exit_code, 0);
  ASSERT_EQ(run_command(nmc_cmd("generate molecule -q -o " + b)).exit_code, 0);
  EXPECT_EQ(test::read_file_bytes(a), test::read_file_bytes(b));
  nlohmann::json info = run_json("info --json " + a);
  ASSERT_FALSE(info.is_discarded());
  EXPECT_GE(info["referenced_vertices"].get<int>(), 10000);
  EXPECT_LE(info["referenced_vertices"].get<int>(), 30000);
  EXPECT_GE(info["genus"].get<int>(), 1);
  EXPECT_EQ(info["boundary_loops"].get<int>(), 0);
  EXPECT_EQ(info["non_manifold_vertices"].get<int>(), 0);
  EXPECT_TRUE(info["consistently_oriented"].get<bool>());
  // No temp file is left next to the output.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);
}

TEST(Cli, WriteFailuresLeaveNoFile) {
  std::string dir = test::make_temp_dir();
  test::CommandResult r = run_command(nmc_cmd("generate icosphere -q -o " + dir + "/missing/x.ply"));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("nmc: error:"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/missing"));
  r = run_command(nmc_cmd("generate icosphere -q -o " + dir + "/x.xyz"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/x.xyz"));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Cli, BadInputFilesExitTwoWithWhereInTheMessage) {
  std::string dir = test::make_temp_dir();
  struct Case {
    const char* name;
    const char* content;
    const char* where;  // a substring the message must contain
  };
  const Case cases[] = {
      {"empty.off", "", "empty"},
      {"truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n", "line"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "out of range"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n", "line 4"},
      {"billions.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n",
       "4000000000"},
      {"garbage.ply", "\x13\x37\xfe\xff random bytes", "ply"},
  };
  for (const Case& c : cases) {
    std::string path = dir + "/" + c.name;
    test::write_file_bytes(path, c.content);
    test::CommandResult r = run_command(nmc_cmd("info " + path));
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("nmc: error: " + path + ":", 0), 0u) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
  test::CommandResult r = run_command(nmc_cmd("info " + dir + "/absent.off"));
  EXPECT_EQ(r.exit_code, 2);
  test::write_file_bytes(dir + "/mesh.stl", "solid x\n");
  r = run_command(nmc_cmd("info " + dir + "/mesh.stl"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
}

// ../shared/data/meshes/MANIFEST.md, row by row. The diagonal is given to the
// digits printed there, and is compared to half a unit of its last digit.
struct ManifestRow {
  const char* file;
  int vertices, faces, components, boundary_loops, non_manifold_vertices, euler, genus;
  const char* diag;
  bool outward;
};
constexpr ManifestRow kManifest[] = {
    {"fertility.off", 4494, 9000, 1, 0, 0, -6, 4, "256.653", true},
    {"max-planck-5k.off", 5272, 10540, 1, 0, 0, 2, 0, "460.951", true},
    {"fandisk.off", 6475, 12946, 1, 0, 0, 2, 0, "7.61559", true},
    {"rocker-arm.off", 10044, 20088, 1, 0, 0, 0, 1, "1.165", true},
    {"dinosaur.off", 14000, 27996, 1, 0, 0, 2, 0, "156.16", true},
    {"skull.off", 20002, 40000, 1, 0, 0, 2, 0, "32.1081", true},
    {"bunny.off", 35947, 69451, 1, 5, 0, -3, 0, "0.250247", true},
    {"armadillo-43k.off", 43243, 86482, 1, 0, 0, 2, 0, "1.51164", true},
    {"horse.off", 48485, 96966, 1, 0, 0, 2, 0, "0.253041", false},
    {"feline.off", 49864, 99732, 1, 0, 0, -2, 2, "1.88782", true},
    {"nefertiti.off", 49971, 99938, 1, 0, 0, 2, 0, "658.055", true},
    {"venus.off", 50002, 100000, 1, 0, 0, 2, 0, "1.5648", true},
    {"ogre.off", 62194, 124008, 44, 12, 3, 72, 2, "45.7785", true},
    {"igea.off", 134345, 268686, 1, 0, 0, 2, 0, "0.156399", true},
};

double half_last_digit(const std::string& decimal) {
  auto dot = decimal.find('.');
  int digits = dot == std::string::npos ? 0 : static_cast<int>(decimal.size() - dot - 1);
  return 0.5 * std::pow(10.0, -digits);
}

TEST(Cli, InfoMatchesTheManifestOnEverySharedMesh) {
  NMC_REQUIRE_SHARED_MESHES();
  for (const ManifestRow& row : kManifest) {
    SCOPED_TRACE(row.file);
    nlohmann::json j = run_json("info --json " + test::shared_mesh_path(row.file));
    ASSERT_FALSE(j.is_discarded());
    EXPECT_EQ(j["vertices"].get<int>(), row.vertices);
    EXPECT_EQ(j["faces"].get<int>(), row.faces);
    EXPECT_EQ(j["components"].get<int>(), row.components);
    EXPECT_EQ(j["boundary_loops"].get<int>(), row.boundary_loops);
    EXPECT_EQ(j["non_manifold_edges"].get<int>(), 0);
    EXPECT_EQ(j["non_manifold_vertices"].get<int>(), row.non_manifold_vertices);
    EXPECT_EQ(j["degenerate_faces"].get<int>(), 0);
    // Not in the MANIFEST: four ogre faces have collinear corners.
    EXPECT_EQ(j["zero_area_faces"].get<int>(), std::string(row.file) == "ogre.off" ? 4 : 0);
    EXPECT_EQ(j["duplicate_faces"].get<int>(), 0);
    EXPECT_EQ(j["euler_characteristic"].get<int>(), row.euler);
    EXPECT_EQ(j["genus"].get<int>(), row.genus);
    EXPECT_TRUE(j["consistently_oriented"].get<bool>());
    EXPECT_EQ(j["signed_volume"].get<double>() > 0, row.outward);
    EXPECT_NEAR(j["bbox_diag"].get<double>(), std::stod(row.diag), half_last_digit(row.diag));
  }
  // bunny: 1,113 unreferenced vertices (MANIFEST notes).
  nlohmann::json bunny = run_json("info --json " + test::shared_mesh_path("bunny.off"));
  EXPECT_EQ(bunny["referenced_vertices"].get<int>(), 34834);
}

TEST(Cli, MetricReportsConsistentFigures) {
  std::string dir = test::make_temp_dir();
  std::string a = dir + "/a.ply", b = dir + "/b.ply";
  ASSERT_EQ(run_command(nmc_cmd("generate molecule -q --resolution 32 -o " + a)).exit_code, 0);
  ASSERT_EQ(run_command(nmc_cmd("generate molecule -q --resolution 32 --noise 0.001 -o " + b)).exit_code, 0);
  nlohmann::json same = run_json("metric -q --json --samples 20000 " + a + " " + a);
  ASSERT_FALSE(same.is_discarded());
  EXPECT_EQ(same["max"].get<double>(), 0.0);
  EXPECT_TRUE(same["psnr_db"].is_null());  // +infinity is not JSON
  nlohmann::json j = run_json("metric -q --json --samples 20000 " + a + " " + b);
  ASSERT_FALSE(j.is_discarded());
  for (const char* key : {"rms_rel", "max_rel", "mean_rel", "psnr_db", "diag", "samples"})
    EXPECT_TRUE(j.contains(key)) << key;
  double rms_rel = j["rms_rel"].get<double>();
  // Each vertex moved by exactly 1e-3 of the diagonal: surface distances are
  // at most that, and on average a sizeable fraction of it.
  EXPECT_LE(j["max_rel"].get<double>(), 1e-3 * (1 + 1e-9));
  EXPECT_GT(rms_rel, 1e-4);
  EXPECT_NEAR(j["psnr_db"].get<double>(), -20 * std::log10(rms_rel), 1e-9);
  EXPECT_EQ(j["rms"].get<double>(), std::max(j["a_to_b"]["rms"].get<double>(), j["b_to_a"]["rms"].get<double>()));
  EXPECT_EQ(j["samples"].get<int>(), 20000);
  EXPECT_GE(j["a_to_b"]["samples"].get<int>(), 20000);
}

TEST(Cli, RemeshTheMoleculeToNrmAndMesh) {
  std::string dir = test::make_temp_dir();
  const std::string in = dir + "/m.ply";
  ASSERT_EQ(run_command(nmc_cmd("generate molecule -q --resolution 32 -o " + in)).exit_code, 0);
  // The automatic coding choice of this molecule's base (92 of 14, 23, 35,
  // 56, 92), forced: 2 remeshes instead of 6 or more (30 s under ASan). The
  // automatic choices are tested in remesh_test.cpp.
  nlohmann::json j =
      run_json("remesh -q --json --metric-samples 20000 --base-vertices 92 " + in + " -o " + dir + "/m.nrm");
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["base_choice"], "remesh");  // nmc remesh's default
  for (const char* key :
       {"base_vertices", "base_relaxed", "levels", "vertices", "faces", "non_normal", "non_normal_fraction", "rms_rel",
        "max_rel", "psnr_db", "seconds", "fit_vertices", "fit_rms_offset_rel", "fit_max_offset_rel", "flipped_faces",
        "unfolded_vertices", "untangled_vertices", "refine_fallback_threshold", "feature_angle_deg"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["feature_angle_deg"].get<double>(), 0.0);  // none asked; the molecule has no flipped face to retry
  EXPECT_TRUE(j["seconds"].contains("fit"));
  EXPECT_TRUE(j["seconds"].contains("untangle"));
  const int input_vertices = j["input_vertices"].get<int>();
  EXPECT_GE(j["vertices"].get<int>(), input_vertices * 7 / 10);  // about as many as the input
  EXPECT_LE(j["vertices"].get<int>(), input_vertices * 3 / 2);
  // Measured 69.24 dB and 4.5 % non-normal (base 92, the 1.3·√V candidate,
  // relaxed; 2026-12-17). Before that candidate: base 23, 68.49 dB and 8.9 %;
  // before the sliver fix and the base relaxation 63.3 dB and 32 %.
  EXPECT_GT(j["psnr_db"].get<double>(), 67.0);
  EXPECT_LT(j["non_normal_fraction"].get<double>(), 0.07);
  // The untangling against none (--no-untangle): measured (Release,
  // 2026-12-21) 0 against 91 flipped faces of ~15K, 84 vertices moved,
  // non-normal 4.6 -> 4.9 %, 71.38 -> 71.36 dB.
  nlohmann::json tangled = run_json("remesh -q --json --no-untangle --metric-samples 20000 --base-vertices 92 " + in +
                                    " -o " + dir + "/t.ply");
  ASSERT_FALSE(tangled.is_discarded());
  EXPECT_EQ(tangled["untangled_vertices"].get<int>(), 0);
  EXPECT_GT(j["untangled_vertices"].get<int>(), 0);
  EXPECT_LE(j["flipped_faces"].get<int>(), tangled["flipped_faces"].get<int>() / 10);
  EXPECT_GE(j["psnr_db"].get<double>(), tangled["psnr_db"].get<double>() - 0.2);
  EXPECT_LE(j["non_normal_fraction"].get<double>(), tangled["non_normal_fraction"].get<double>() + 0.02);
  // The normal fit against the pierced remesh (--no-fit), both without the
  // untangling: measured (Release, 2026-12-17) 71.38 against 69.17 dB, 7,444
  // vertices moved, 82 and 81 flipped faces of ~15K (folds of the
  // parameterization, RESULTS §3; 91 and 93 since the fold repair and the
  // fallbacks' nearest point, 2026-12-20).
  nlohmann::json pierced =
      run_json("remesh -q --json --no-fit --no-untangle --metric-samples 20000 --base-vertices 92 " + in + " -o " +
               dir + "/p.ply");
  ASSERT_FALSE(pierced.is_discarded());
  EXPECT_EQ(pierced["fit_vertices"].get<int>(), 0);
  EXPECT_GT(tangled["fit_vertices"].get<int>(), tangled["vertices"].get<int>() / 2);
  EXPECT_GE(tangled["psnr_db"].get<double>(), pierced["psnr_db"].get<double>() + 1.0);
  EXPECT_LE(tangled["flipped_faces"].get<double>(), 0.01 * tangled["faces"].get<double>());
  EXPECT_LE(tangled["flipped_faces"].get<int>(), pierced["flipped_faces"].get<int>() + 2);
  // The fold repair against none (--no-unfold), both without the
  // untangling: measured (Release, 2026-12-20) 91 against 97 flipped faces,
  // 11 vertices moved, 71.38 dB both.
  nlohmann::json folded =
      run_json("remesh -q --json --no-unfold --no-untangle --metric-samples 20000 --base-vertices 92 " + in + " -o " +
               dir + "/u.ply");
  ASSERT_FALSE(folded.is_discarded());
  EXPECT_EQ(folded["unfolded_vertices"].get<int>(), 0);
  EXPECT_GT(tangled["unfolded_vertices"].get<int>(), 0);
  EXPECT_LT(tangled["flipped_faces"].get<int>(), folded["flipped_faces"].get<int>());
  EXPECT_GE(tangled["psnr_db"].get<double>(), folded["psnr_db"].get<double>() - 0.1);
  nlohmann::json info = run_json("info --json " + dir + "/m.nrm");
  EXPECT_EQ(info["genus"].get<int>(), 1);
  EXPECT_EQ(info["vertices"].get<int>(), j["vertices"].get<int>());
  // A non-manifold input stops with exit 5 and no output.
  test::write_file_bytes(dir + "/fin.off",
                         "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  test::CommandResult r = run_command(nmc_cmd("remesh -q " + dir + "/fin.off -o " + dir + "/fin.nrm"));
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/fin.nrm"));
}

// --base-choice passes through nmc encode: with "remesh" it codes the base
// nmc remesh chooses by default (a 1,152-vertex torus: 67 base vertices, where
// the coding choice takes 27; on the default 512-vertex torus both take 29
// since the remesh choice keeps within 10 % non-normal: its 67 had 14.7 %).
TEST(Cli, EncodeTakesTheRemeshBaseChoice) {
  const std::string dir = test::make_temp_dir();
  const std::string in = dir + "/t.off";
  ASSERT_EQ(run_command(nmc_cmd("generate torus --detail 6 -q -o " + in)).exit_code, 0);
  nlohmann::json remesh = run_json("remesh -q --json --metric-samples 5000 " + in + " -o " + dir + "/t.nrm");
  nlohmann::json encode =
      run_json("encode -q --json --metric-samples 5000 --base-choice remesh " + in + " -o " + dir + "/t.nmc");
  ASSERT_FALSE(remesh.is_discarded());
  ASSERT_FALSE(encode.is_discarded());
  EXPECT_EQ(remesh["base_choice"], "remesh");
  EXPECT_EQ(encode["remesh"]["base_choice"], "remesh");
  EXPECT_EQ(encode["remesh"]["base_vertices"].get<int>(), remesh["base_vertices"].get<int>());
  EXPECT_GT(remesh["base_vertices"].get<int>(), 27);  // larger than the coding choice here
}

TEST(Cli, InfoOnASemiRegularRemesh) {
  std::string dir = test::make_temp_dir();
  std::string path = dir + "/torus.nrm";
  ASSERT_EQ(run_command(nmc_cmd("generate torus --detail 1 --levels 3 -q -o " + path)).exit_code, 0);
  nlohmann::json j = run_json("info --json " + path);
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["type"], "nrm");
  EXPECT_EQ(j["levels"].get<int>(), 3);
  EXPECT_EQ(j["base_vertices"].get<int>(), 32);  // an 8x4 torus
  EXPECT_EQ(j["base_faces"].get<int>(), 64);
  EXPECT_EQ(j["faces"].get<int>(), 64 * 64);     // three uniform 1-to-4 splits
  EXPECT_EQ(j["vertices"].get<int>(), 32 * 64);  // a closed torus: V = F / 2
  EXPECT_EQ(j["genus"].get<int>(), 1);
  // A damaged .nrm is a parse error (exit 2) naming the file.
  std::vector<std::uint8_t> bytes = test::read_file_bytes(path);
  std::string cut(bytes.begin(), bytes.begin() + 40);
  test::write_file_bytes(dir + "/cut.nrm", cut);
  test::CommandResult r = run_command(nmc_cmd("info " + dir + "/cut.nrm"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cut.nrm: nrm: byte"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace nmc
