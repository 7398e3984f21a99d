// nmc info: counts, topology and bounding box of a mesh.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "nmc/io.h"
#include "nmc/mesh.h"

namespace nmc::cli {
namespace {

struct InfoArgs {
  std::string input;
  bool json = false, quiet = false;
};

nlohmann::json info_json(const std::string& path, const MeshInfo& info) {
  nlohmann::json bbox = nullptr;
  if (!info.bbox.empty())
    bbox = {{"min", {info.bbox.min.x, info.bbox.min.y, info.bbox.min.z}},
            {"max", {info.bbox.max.x, info.bbox.max.y, info.bbox.max.z}}};
  return {{"file", path},
          {"type", "mesh"},
          {"vertices", info.vertices},
          {"referenced_vertices", info.referenced_vertices},
          {"unreferenced_vertices", info.vertices - info.referenced_vertices},
          {"faces", info.faces},
          {"edges", info.edges},
          {"components", info.components},
          {"boundary_loops", info.boundary_loops},
          {"boundary_edges", info.boundary_edges},
          {"non_manifold_edges", info.non_manifold_edges},
          {"non_manifold_vertices", info.non_manifold_vertices},
          {"manifold", info.non_manifold_edges == 0 && info.non_manifold_vertices == 0},
          {"degenerate_faces", info.degenerate_faces},
          {"duplicate_faces", info.duplicate_faces},
          {"euler_characteristic", info.euler_characteristic},
          {"genus", info.genus},
          {"bbox", bbox},
          {"bbox_diag", info.bbox_diag},
          {"consistently_oriented", info.consistently_oriented},
          {"signed_volume", info.signed_volume},
          {"surface_area", info.surface_area}};
}

int run_info(const InfoArgs& args) {
  Result<TriangleMesh> mesh = read_mesh(args.input);
  if (!mesh.ok()) return report_error(mesh.status());
  MeshInfo info = compute_mesh_info(*mesh);
  if (args.json) {
    print_json(info_json(args.input, info));
    return kExitOk;
  }
  std::printf("%s\n", args.input.c_str());
  std::printf("  vertices              %zu (%zu referenced, %zu unreferenced)\n", info.vertices,
              info.referenced_vertices, info.vertices - info.referenced_vertices);
  std::printf("  faces                 %zu\n", info.faces);
  std::printf("  edges                 %zu\n", info.edges);
  std::printf("  components            %zu\n", info.components);
  std::printf("  boundary loops        %zu (%zu boundary edges)\n", info.boundary_loops, info.boundary_edges);
  std::printf("  non-manifold          %zu edges, %zu vertices\n", info.non_manifold_edges,
              info.non_manifold_vertices);
  std::printf("  degenerate faces      %zu\n", info.degenerate_faces);
  std::printf("  duplicate faces       %zu\n", info.duplicate_faces);
  std::printf("  euler characteristic  %lld\n", info.euler_characteristic);
  std::printf("  genus                 %lld\n", info.genus);
  if (!info.bbox.empty())
    std::printf("  bbox                  [%.9g %.9g %.9g] - [%.9g %.9g %.9g]\n", info.bbox.min.x,
                info.bbox.min.y, info.bbox.min.z, info.bbox.max.x, info.bbox.max.y, info.bbox.max.z);
  std::printf("  bbox diagonal         %.9g\n", info.bbox_diag);
  std::printf("  consistently oriented %s (signed volume %.9g: %s)\n", info.consistently_oriented ? "yes" : "no",
              info.signed_volume, info.signed_volume >= 0 ? "outward" : "inside-out");
  std::printf("  surface area          %.9g\n", info.surface_area);
  return kExitOk;
}

}  // namespace

Runner add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  app.add_option("file", args->input, "A mesh (.ply, .obj, .off)")->required();
  app.add_flag("--json", args->json, "Print a JSON object on stdout");
  app.add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  return [args] { return run_info(*args); };
}

}  // namespace nmc::cli
