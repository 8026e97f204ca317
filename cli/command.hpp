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

// Runs the subcommand `name` with `arguments` as if given on the command line (a study runs
// `knudsen compare` on each point this way, so that a point's report is exactly that command's),
// with what it writes to stdout and stderr returned in `out` and `err`. Its errors propagate as
// exceptions.
void run_command(const std::string& name, const std::vector<std::string>& arguments,
                 std::string& out, std::string& err);

}  // namespace knudsen::cli
