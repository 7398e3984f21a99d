// nmc metric: METRO-style surface distance between two meshes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "nmc/io.h"
#include "nmc/metric.h"

namespace nmc::cli {
namespace {

struct MetricArgs {
  std::string a, b;
  MetricOptions options;
  bool json = false, quiet = false;
};

nlohmann::json one_sided_json(const OneSidedError& e, double diag) {
  return {{"samples", e.samples},      {"mean", e.mean},          {"rms", e.rms},           {"max", e.max},
          {"mean_rel", e.mean / diag}, {"rms_rel", e.rms / diag}, {"max_rel", e.max / diag}};
}

int run_metric(const MetricArgs& args) {
  Progress progress{args.quiet};
  Status valid = args.options.validate();
  if (!valid.ok()) return report_error(valid);
  Result<TriangleMesh> a = read_mesh(args.a);
  if (!a.ok()) return report_error(a.status());
  Result<TriangleMesh> b = read_mesh(args.b);
  if (!b.ok()) return report_error(b.status());
  progress.stage("metric: " + std::to_string(args.options.samples) + " samples each way, A = " + args.a +
                 ", B = " + args.b);
  auto start = std::chrono::steady_clock::now();
  Result<ErrorReport> report = measure_error(*a, *b, args.options);
  if (!report.ok()) return report_error(report.status());
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.stage("metric: done in " + std::to_string(seconds) + " s");
  const ErrorReport& r = *report;
  if (args.json) {
    print_json({{"a", args.a},
                {"b", args.b},
                {"diag", r.diag},
                {"samples", args.options.samples},
                {"mean", r.mean},
                {"rms", r.rms},
                {"max", r.max},
                {"mean_rel", r.mean_rel()},
                {"rms_rel", r.rms_rel()},
                {"max_rel", r.max_rel()},
                {"psnr_db", json_number(r.psnr_db())},
                {"a_to_b", one_sided_json(r.a_to_b, r.diag)},
                {"b_to_a", one_sided_json(r.b_to_a, r.diag)},
                {"seconds", seconds}});
    return kExitOk;
  }
  std::printf("A = %s, B = %s, diagonal of A = %.9g\n", args.a.c_str(), args.b.c_str(), r.diag);
  std::printf("%-10s %10s %14s %14s %14s %12s %12s %12s\n", "direction", "samples", "mean", "rms", "max", "mean_rel",
              "rms_rel", "max_rel");
  auto row = [&](const char* name, std::size_t samples, double mean, double rms, double max) {
    std::printf("%-10s %10zu %14.7g %14.7g %14.7g %12.5e %12.5e %12.5e\n", name, samples, mean, rms, max, mean / r.diag,
                rms / r.diag, max / r.diag);
  };
  row("A->B", r.a_to_b.samples, r.a_to_b.mean, r.a_to_b.rms, r.a_to_b.max);
  row("B->A", r.b_to_a.samples, r.b_to_a.mean, r.b_to_a.rms, r.b_to_a.max);
  row("symmetric", r.a_to_b.samples + r.b_to_a.samples, r.mean, r.rms, r.max);
  std::printf("PSNR = 20 log10(diag / rms) = %.3f dB\n", r.psnr_db());
  return kExitOk;
}

}  // namespace

Runner add_metric_command(CLI::App& app) {
  auto args = std::make_shared<MetricArgs>();
  app.add_option("a", args->a, "Reference mesh A (its diagonal normalizes the figures)")->required();
  app.add_option("b", args->b, "Mesh B")->required();
  app.add_option("--samples", args->options.samples,
                 "Area-uniform face points per direction, besides every vertex (mean and RMS over the face points, max "
                 "over all)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 32))
      ->capture_default_str();
  app.add_option("--seed", args->options.seed, "Seed of the face sampling")->capture_default_str();
  app.add_option("--threads", args->options.threads, "Threads (0 = all cores)")
      ->check(CLI::Range(0u, 256u))
      ->capture_default_str();
  app.add_flag("--json", args->json, "Print a JSON object on stdout");
  app.add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  return [args] { return run_metric(*args); };
}

}  // namespace nmc::cli
