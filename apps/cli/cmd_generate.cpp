// nmc generate: meshes we own, so the demo and tests need no data.
#include <chrono>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "mesh/nrm_format.h"
#include "nmc/generate.h"
#include "nmc/io.h"
#include "wavelet/wavelet.h"

namespace nmc::cli {
namespace {

struct GenerateArgs {
  std::string shape = "molecule";
  std::string output;
  std::uint64_t seed = 1;
  int resolution = MoleculeOptions{}.resolution;
  int detail = 4;
  double noise = 0;
  int levels = 3;
  bool ascii = false, json = false, quiet = false;
};

// Moves every vertex by `noise_rel` × the bbox diagonal along its own random
// direction (deterministic for a seed): a perturbed copy for the demo's metric.
void perturb(TriangleMesh& mesh, double noise_rel, std::uint64_t seed) {
  const double amplitude = noise_rel * referenced_bounding_box(mesh).diagonal();
  std::uint64_t state = seed ^ 0x6e6d632d6e6f6973ull;
  auto uniform = [&state] {  // SplitMix64, mapped to [-1, 1)
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0;
  };
  for (Vec3d& p : mesh.positions) {
    Vec3d d;
    do d = {uniform(), uniform(), uniform()};
    while (squared_norm(d) > 1.0 || squared_norm(d) < 1e-6);
    p += (amplitude / norm(d)) * d;
  }
}

bool is_nrm_path(const std::string& path) { return path.size() >= 4 && path.compare(path.size() - 4, 4, ".nrm") == 0; }

// A semi-regular surface: the shape as base mesh, refined uniformly with
// Butterfly subdivision (zero details).
int write_semi_regular(const GenerateArgs& args, const TriangleMesh& base, const Progress& progress) {
  Result<SemiRegularMesh> hierarchy = SemiRegularMesh::from_base(base);
  if (!hierarchy.ok()) return report_error(hierarchy.status());
  SemiRegularSurface surface;
  surface.mesh = std::move(hierarchy).value();
  surface.mesh.split_uniformly(args.levels);
  surface.mesh.canonicalize();
  WaveletCoefficients zero;
  zero.scale = base.positions;
  zero.details.assign(surface.mesh.num_vertices() - surface.mesh.num_base_vertices(), Vec3d{});
  surface.positions = inverse_transform(surface.mesh, zero, WaveletTransform::Butterfly);
  surface.source_vertices = surface.positions.size();
  const std::string bytes = serialize_nrm(surface);
  Status written = write_file_atomic(args.output, {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  if (!written.ok()) return report_write_error(written);
  progress.stage("generate: wrote " + args.output + " (" + std::to_string(args.levels) + " levels, " +
                 std::to_string(surface.positions.size()) + " vertices)");
  if (args.json)
    print_json({{"shape", args.shape},
                {"output", args.output},
                {"levels", args.levels},
                {"vertices", surface.positions.size()},
                {"bytes", bytes.size()}});
  return kExitOk;
}

int run_generate(const GenerateArgs& args) {
  Progress progress{args.quiet};
  auto start = std::chrono::steady_clock::now();
  // Validate the output path before any work: an unknown extension is a usage problem.
  const bool nrm = is_nrm_path(args.output);
  Result<MeshFormat> format = mesh_format_from_path(args.output);
  if (!nrm && !format.ok()) return report_error(format.status().with_prefix(args.output));

  TriangleMesh mesh;
  if (args.shape == "molecule") {
    MoleculeOptions options;
    options.seed = args.seed;
    options.resolution = args.resolution;
    progress.stage("generate: molecule, seed " + std::to_string(args.seed) + ", resolution " +
                   std::to_string(args.resolution));
    Result<TriangleMesh> generated = generate_molecule(options);
    if (!generated.ok()) return report_error(generated.status());
    mesh = std::move(generated).value();
  } else if (args.shape == "icosphere") {
    mesh = make_icosphere(args.detail);
  } else if (args.shape == "torus") {
    mesh = make_torus(8 * args.detail, 4 * args.detail);
  } else if (args.shape == "plane") {
    mesh = make_plane_grid(4 * args.detail);
  } else if (args.shape == "cylinder") {
    mesh = make_open_cylinder(8 * args.detail, 2 * args.detail);
  } else {
    mesh = make_two_spheres(args.detail);
  }
  if (args.noise > 0) perturb(mesh, args.noise, args.seed);
  if (nrm) return write_semi_regular(args, mesh, progress);
  WriteOptions write_options;
  write_options.ascii = args.ascii;
  Status written = write_mesh(args.output, mesh, write_options);
  if (!written.ok()) return report_write_error(written);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.stage("generate: wrote " + args.output + " (" + std::to_string(mesh.positions.size()) + " vertices, " +
                 std::to_string(mesh.triangles.size()) + " faces)");
  if (args.json)
    print_json({{"shape", args.shape},
                {"output", args.output},
                {"vertices", mesh.positions.size()},
                {"faces", mesh.triangles.size()},
                {"seconds", seconds}});
  return kExitOk;
}

}  // namespace

Runner add_generate_command(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  app.add_option("shape", args->shape, "molecule | icosphere | torus | plane | cylinder | two-spheres")
      ->check(CLI::IsMember({"molecule", "icosphere", "torus", "plane", "cylinder", "two-spheres"}))
      ->capture_default_str();
  app.add_option("-o,--output", args->output,
                 "Output mesh (.ply, .obj or .off), or .nrm: the shape as a base mesh refined uniformly")
      ->required();
  app.add_option("--levels", args->levels, ".nrm output: levels of Butterfly subdivision")
      ->check(CLI::Range(0, 8))
      ->capture_default_str();
  app.add_option("--seed", args->seed, "Molecule: seed of the side groups and jitter")->capture_default_str();
  app.add_option("--resolution", args->resolution, "Molecule: grid cells along the longest side")
      ->check(CLI::Range(8, 1024))
      ->capture_default_str();
  app.add_option("--detail", args->detail, "Test shapes: subdivision level or segment multiplier")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  app.add_option("--noise", args->noise, "Move each vertex by NOISE x bbox diagonal in a random direction")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_flag("--ascii", args->ascii, "Write ASCII PLY instead of binary");
  app.add_flag("--json", args->json, "Print a JSON report on stdout");
  app.add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  return [args] { return run_generate(*args); };
}

}  // namespace nmc::cli
