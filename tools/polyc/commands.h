// Subcommand registry of the polyc driver: each cmd_*.cpp adds itself with POLYC_COMMAND.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace polyc::cli {

// Exit statuses follow compiler conventions.
enum ExitStatus { kOk = 0, kError = 1, kUsage = 2 };

// A subcommand installs its options on `sub` and returns the action to run when chosen.
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct Command {
  std::string name, help;
  CommandSetup setup;
};

std::vector<Command>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string help, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

} // namespace polyc::cli

#define POLYC_CONCAT_(a, b) a##b
#define POLYC_CONCAT(a, b) POLYC_CONCAT_(a, b)
// Variadic so that the setup lambda may contain commas.
#define POLYC_COMMAND(name, help, ...) \
  static ::polyc::cli::CommandRegistrar POLYC_CONCAT(polyc_command_, __COUNTER__)(name, help, __VA_ARGS__)
