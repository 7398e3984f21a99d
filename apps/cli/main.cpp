// nmc — progressive compression of dense triangle meshes with normal meshes.
// The command-line front end: subcommand dispatch, exit codes, last-resort
// error handling (no exception or abort escapes main).
#include <CLI/CLI.hpp>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <exception>
#include <iostream>
#include <map>
#include <new>
#include <string>

#include "cli_common.h"
#include "commands.h"

namespace {

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 usage error, 2 cannot read or parse input, 3 unsupported format or\n"
    "feature, 4 cannot write output, 5 mesh unsuitable for the operation, 70 internal error.";

// The allocator policy of a process that runs one job (glibc): blocks of up
// to 32 MiB come from the heap instead of their own mappings, and freed
// memory is kept, so that each stage reuses the pages the one before it
// touched rather than faulting in fresh ones. A fresh page is expensive on
// a virtual machine (9 us per 4 KiB measured on the project's machines):
// decoding venus's stream took 7,170 page faults and 136-142 ms of CPU with
// glibc's defaults, 4,270 and 97-103 ms this way (docs/RESULTS.md section 4).
// The library sets no policy of its own: this is the application's choice.
void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest accepted value on 64-bit
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

int run(int argc, char** argv) {
  keep_freed_memory();
  CLI::App app{"nmc: progressive compression of dense triangle meshes with normal meshes", "nmc"};
  app.footer(kExitCodesHelp);
  app.require_subcommand(1);
  app.set_version_flag("--version", "nmc 0.1.0");
  app.get_formatter()->column_width(34);

  std::map<CLI::App*, nmc::cli::Runner> runners;
  auto add = [&](nmc::cli::Runner (*adder)(CLI::App&), const char* name, const char* description) {
    CLI::App* sub = app.add_subcommand(name, description);
    sub->footer(kExitCodesHelp);
    runners[sub] = adder(*sub);
  };
  add(nmc::cli::add_generate_command, "generate", "Generate a mesh we own (the default 'molecule', or a test shape)");
  add(nmc::cli::add_info_command, "info", "Print a mesh's counts, topology and bounding box");
  add(nmc::cli::add_metric_command, "metric", "METRO-style error between two meshes (A is the reference)");
  add(nmc::cli::add_remesh_command, "remesh", "Normal remesh of a mesh (.nrm for encode, or a mesh to view)");
  add(nmc::cli::add_encode_command, "encode",
      "Compress a mesh (remesh + wavelets + zerotrees), or a .nrm remesh, to a progressive .nmc stream");
  add(nmc::cli::add_decode_command, "decode", "Decode a .nmc stream, or its first bytes, to a mesh");
  add(nmc::cli::add_rd_command, "rd",
      "Rate-distortion curves of a mesh: nmc (Butterfly, Loop) and peers, rd.csv + rd.svg");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nmc: error: " << e.what() << "\n(run 'nmc --help' or 'nmc SUBCOMMAND --help')\n";
    return nmc::cli::kExitUsage;
  }
  for (auto& [sub, runner] : runners)
    if (sub->parsed()) return runner();
  return nmc::cli::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "nmc: error: out of memory\n";
    return nmc::cli::kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "nmc: error: internal error: " << e.what() << '\n';
    return nmc::cli::kExitInternal;
  } catch (...) {
    std::cerr << "nmc: error: internal error\n";
    return nmc::cli::kExitInternal;
  }
}
