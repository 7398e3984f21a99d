// The subcommands. Each registers its options on a CLI11 subcommand and
// returns the function that runs it (returning an exit code).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace nmc::cli {

using Runner = std::function<int()>;

Runner add_generate_command(CLI::App& app);
Runner add_info_command(CLI::App& app);
Runner add_metric_command(CLI::App& app);
Runner add_remesh_command(CLI::App& app);
Runner add_encode_command(CLI::App& app);
Runner add_decode_command(CLI::App& app);
Runner add_rd_command(CLI::App& app);

}  // namespace nmc::cli
