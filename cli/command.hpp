#pragma once
// The `knudsen` executable's subcommands. Each lives in its own file and registers itself, so a new
// subcommand is one new file (plus its line in cli/CMakeLists.txt).

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace knudsen::cli {

struct Command {
  std::string name;
  std::string description;
  // Adds the subcommand's options to `app` and returns the action to run once they are parsed.
  std::function<std::function<void()>(CLI::App& app)> configure;
};

bool register_command(Command command);
const std::vector<Command>& commands();  // sorted by name

}  // namespace knudsen::cli
