// nmc remesh: an irregular mesh to a semi-regular normal mesh (.nrm for
// `nmc encode`, or a mesh file for viewing).
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "mesh/nrm_format.h"
#include "nmc/io.h"
#include "nmc/metric.h"
#include "nmc/remesh.h"

namespace nmc::cli {
namespace {

struct RemeshArgs {
  std::string input, output;
  RemeshOptions options;
  std::size_t metric_samples = 300000;
  bool parametric = false, json = false, quiet = false;
};

int run_remesh(RemeshArgs args) {
  Progress progress{args.quiet};
  const bool nrm = args.output.size() >= 4 && args.output.compare(args.output.size() - 4, 4, ".nrm") == 0;
  if (!nrm) {
    Result<MeshFormat> format = mesh_format_from_path(args.output);
    if (!format.ok()) return report_error(format.status().with_prefix(args.output));
  }
  Status valid = args.options.validate();
  if (!valid.ok()) return report_error(valid);
  Result<TriangleMesh> input = read_mesh(args.input);
  if (!input.ok()) return report_error(input.status());
  args.options.quiet = args.quiet;
  args.options.pierce = !args.parametric;
  auto start = std::chrono::steady_clock::now();
  Result<RemeshResult> result = normal_remesh(*input, args.options);
  if (!result.ok()) return report_error(result.status().with_prefix(args.input));
  const RemeshStats& s = result->stats;
  const SemiRegularSurface& surface = *result->surface;
  TriangleMesh remesh = surface.mesh.extract(surface.positions);
  Status written;
  if (nrm) {
    const std::string bytes = serialize_nrm(surface);
    written = write_file_atomic(args.output, {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  } else {
    written = write_mesh(args.output, remesh);
  }
  if (!written.ok()) return report_write_error(written);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.stage("remesh: measuring the remesh against the input (" + std::to_string(args.metric_samples) +
                 " samples)");
  auto metric_start = std::chrono::steady_clock::now();
  MetricOptions metric_options;
  metric_options.samples = args.metric_samples;
  Result<ErrorReport> error = measure_error(*input, remesh, metric_options);
  if (!error.ok()) return report_error(error.status());
  const double metric_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - metric_start).count();
  progress.stage("remesh: " + std::to_string(s.base_vertices) + " base vertices, " + std::to_string(s.levels) +
                 " levels, " + std::to_string(s.vertices) + " vertices, " + std::to_string(s.non_normal) +
                 " non-normal, PSNR " + std::to_string(error->psnr_db()) + " dB; wrote " + args.output);
  if (args.json) {
    nlohmann::json report = remesh_stats_json(s, args.options.base_choice);
    report["input"] = args.input;
    report["output"] = args.output;
    report["fit_rms_offset_rel"] = s.fit_rms_offset / error->diag;
    report["fit_max_offset_rel"] = s.fit_max_offset / error->diag;
    report["rms_rel"] = error->rms_rel();
    report["max_rel"] = error->max_rel();
    report["psnr_db"] = json_number(error->psnr_db());
    report["seconds"] = {{"simplify", s.seconds_simplify},
                         {"refine", s.seconds_refine},
                         {"fit", s.seconds_fit},
                         {"untangle", s.seconds_untangle},
                         {"total", total},
                         {"metric", metric_seconds}};
    print_json(report);
  }
  return kExitOk;
}

}  // namespace

Runner add_remesh_command(CLI::App& app) {
  auto args = std::make_shared<RemeshArgs>();
  app.add_option("input", args->input, "Input mesh (.ply, .obj, .off)")->required();
  app.add_option("-o,--output", args->output, "Output: .nrm (for nmc encode) or a mesh (.ply, .obj, .off)")->required();
  args->options.base_choice = BaseChoice::Remesh;  // the closest remesh; encode and rd default to coding
  add_remesh_options(app, args->options, "");
  app.add_option("--metric-samples", args->metric_samples, "Samples per direction for the reported error")
      ->check(CLI::Range(std::size_t{1000}, std::size_t{1} << 26))
      ->capture_default_str();
  app.add_flag("--parametric", args->parametric, "No piercing: every new vertex at its parametric midpoint");
  app.add_flag("--json", args->json, "Print a JSON report on stdout");
  app.add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  return [args] { return run_remesh(*args); };
}

}  // namespace nmc::cli
