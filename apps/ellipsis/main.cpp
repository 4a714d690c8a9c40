// The `ellipsis` program: parses the command line and runs one subcommand. This is the only
// place errors are caught: InputError (bad usage, invalid config, missing or broken input) ->
// exit status 2, anything else -> 1. Messages name the file and line:column where known.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>

#include "command.h"
#include "ellipsis/core/error.h"
#include "ellipsis/core/version.h"

namespace ellipsis::app {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

bool progress_allowed(bool quiet) { return !quiet && isatty(fileno(stderr)); }

}  // namespace ellipsis::app

int main(int argc, char** argv) {
  using namespace ellipsis;
  CLI::App app{"ellipsis: confocal NLOS transient simulation (ellipsoidal path connections) and "
               "reconstruction"};
  app.set_version_flag("--version", std::string(ellipsis::version_string()));
  app.require_subcommand(1);

  auto& registry = app::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, app::CommandRun>> commands;
  for (auto& entry : registry) {
    CLI::App* sub = app.add_subcommand(entry.name, entry.description);
    commands.emplace_back(sub, entry.setup(*sub));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
    return 2;
  } catch (const InputError& e) {
    fmt::print(stderr, "ellipsis: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "ellipsis: failure: {}\n", e.what());
    return 1;
  }
}
