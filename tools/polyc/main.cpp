// polyc: compile lens prescriptions to polynomial ray-transfer code.
// Subcommands live in cmd_*.cpp and register themselves (commands.h).
#include "commands.h"

#include <algorithm>
#include <exception>
#include <iostream>

namespace polyc::cli {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}
} // namespace polyc::cli

int main(int argc, char** argv) {
  using namespace polyc::cli;
  CLI::App app{"polyc: a compiler for polynomial optics (Hullin, Hanika, Heidrich 2012)", "polyc"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "polyc 0.1.0");
  auto& commands = command_registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  std::function<int()> action;
  for (auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    auto run = command.setup(*sub);
    sub->callback([&action, run] { action = run; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }
  try {
    return action ? action() : kUsage;
  } catch (const std::exception& e) {
    std::cerr << "polyc: error: " << e.what() << "\n";
    return kError;
  }
}
