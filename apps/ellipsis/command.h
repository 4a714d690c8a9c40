// Subcommands of the `ellipsis` program register themselves here, one file each
// (cmd_render.cpp, cmd_info.cpp, ...). A command's setup adds its options to its CLI11
// subcommand and returns the function that runs it; that function returns the exit status and
// may throw the libraries' typed errors, which only main() catches.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace ellipsis::app {

using CommandRun = std::function<int()>;
using CommandSetup = std::function<CommandRun(CLI::App& sub)>;

struct CommandEntry {
  std::string name;
  std::string description;
  int order;  // position in `ellipsis --help`
  CommandSetup setup;
};

std::vector<CommandEntry>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, int order, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(description), order, std::move(setup)});
  }
};

// Whether progress output may be drawn: stderr is a terminal and --quiet was not given.
bool progress_allowed(bool quiet);

}  // namespace ellipsis::app
