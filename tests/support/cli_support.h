// Running the nmc command line from the CLI tests.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "support/test_support.h"

namespace nmc::test {

// The command line that runs the nmc executable under test with `args`.
// Built by appending: GCC 12 warns (-Wrestrict, a false positive) on
// "'" + std::string at -O2.
inline std::string nmc_cmd(const std::string& args) {
  std::string command(1, '\'');
  command.append(cli_path()).append("' ").append(args);
  return command;
}

// Runs nmc with `args`, expects exit code 0 (a test failure otherwise) and
// parses stdout as JSON (a discarded value when it is not JSON).
inline nlohmann::json run_json(const std::string& args) {
  CommandResult r = run_command(nmc_cmd(args));
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  return nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
}

}  // namespace nmc::test
