#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <map>

#include "core/base/openmp_wait.h"
#include "tools/command.h"
#include "tools/version.h"

namespace camloc::cli {

std::vector<CommandInfo>& CommandRegistry() {
  static std::vector<CommandInfo> registry;
  return registry;
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return kExitFailure;
}

}  // namespace camloc::cli

int main(int argc, char** argv) {
  using namespace camloc::cli;
  camloc::RestartWithShortOpenMpSpin(argv);  // returns when the environment sets the spin
  CLI::App app{
      "camloc-cli: monocular camera localization in a sparse LiDAR map (the headless twin of "
      "the camloc GUI).\n\nExit codes: 0 success, 1 failure (bad input or failed work; the "
      "message names the file, line and field), 2 bad command line, 130 interrupted (Ctrl-C).",
      "camloc-cli"};
  app.set_version_flag("--version", std::string("camloc ") + camloc::kVersion);
  app.require_subcommand(1);

  auto& registry = CommandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const CommandInfo& a, const CommandInfo& b) { return a.order < b.order; });
  std::map<CLI::App*, std::function<int()>> runners;
  for (auto& cmd : registry) {
    CLI::App* sub = app.add_subcommand(cmd.name);
    runners[sub] = cmd.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const std::exception& e) {
        return Fail(e.what());
      }
    }
  }
  return kExitUsage;
}
