// camloc-cli subcommands register themselves here: each tools/cmd_<name>.cc defines a
// static CommandRegistrar that adds its CLI11 subcommand and the function that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace camloc::cli {

// Exit codes of camloc-cli (documented in --help).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      // the work failed (bad input file, failed computation)
  kExitUsage = 2,        // bad command line
  kExitInterrupted = 130 // cancelled with Ctrl-C (work so far saved where it applies)
};

// Builds the subcommand on `app` and returns the function run when it is chosen.
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

struct CommandInfo {
  std::string name;
  int order;  // position in --help
  CommandSetup setup;
};

std::vector<CommandInfo>& CommandRegistry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, int order, CommandSetup setup) {
    CommandRegistry().push_back({std::move(name), order, std::move(setup)});
  }
};

// Prints "error: <message>" to stderr and returns kExitFailure.
int Fail(const std::string& message);

}  // namespace camloc::cli
