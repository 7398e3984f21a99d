// A downstream program using the installed package: it generates a mesh,
// writes and reads it back, and measures it against itself. Exit 0 only if
// every figure is what it must be.
#include <nmc/generate.h>
#include <nmc/io.h>
#include <nmc/metric.h>

#include <cstdio>

int main() {
  nmc::TriangleMesh sphere = nmc::make_icosphere(2);
  nmc::MeshInfo info = nmc::compute_mesh_info(sphere);
  if (info.referenced_vertices != 162 || info.faces != 320 || info.genus != 0) return 1;
  nmc::Result<std::string> bytes = nmc::serialize_mesh(sphere, nmc::MeshFormat::Off);
  if (!bytes.ok()) return 2;
  nmc::Result<nmc::TriangleMesh> back =
      nmc::parse_mesh({reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size()}, nmc::MeshFormat::Off);
  if (!back.ok() || back->positions != sphere.positions) return 3;
  nmc::MetricOptions options;
  options.samples = 2000;
  nmc::Result<nmc::ErrorReport> report = nmc::measure_error(sphere, *back, options);
  if (!report.ok() || report->max != 0.0) return 4;
  std::puts("consumer: ok");
  return 0;
}
