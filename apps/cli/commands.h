// The subcommands. Each registers its options on a CLI11 subcommand and
// returns the function that runs it (returning an exit code).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "nmc/remesh.h"

namespace nmc::cli {

using Runner = std::function<int()>;

Runner add_generate_command(CLI::App& app);
Runner add_info_command(CLI::App& app);
Runner add_metric_command(CLI::App& app);
Runner add_remesh_command(CLI::App& app);
Runner add_encode_command(CLI::App& app);
Runner add_decode_command(CLI::App& app);
Runner add_rd_command(CLI::App& app);

// --base-vertices, --levels, --max-error, --max-vertices into `options`;
// `prefix` starts each help text ("Remesh: " where other options come first).
void add_remesh_options(CLI::App& app, RemeshOptions& options, const std::string& prefix);

}  // namespace nmc::cli
