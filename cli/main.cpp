// knudsen: kinetic theory of rapid granular flows between thermal walls.
// Exit codes: 0 success, 1 internal error, 2 bad input (named in the message), 3 a solver gave up,
// CLI11's own codes (105, 106, 109, ...) for malformed command lines. Under mpirun a failure on
// one rank ends every rank (MPI_Abort) with that rank's message and status.

#include <algorithm>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "command.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/common/version.hpp"
#include "knudsen/parallel/communicator.hpp"
#include "ranks.hpp"

namespace knudsen::cli {

namespace {
std::vector<Command>& registry() {
  static std::vector<Command> all;
  return all;
}
}  // namespace

bool register_command(Command command) {
  auto& all = registry();
  all.push_back(std::move(command));
  std::sort(all.begin(), all.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  return true;
}

const std::vector<Command>& commands() {
  return registry();
}

void run_command(const std::string& name, const std::vector<std::string>& arguments,
                 std::string& out, std::string& err) {
  const auto command = std::find_if(registry().begin(), registry().end(),
                                    [&](const Command& c) { return c.name == name; });
  if (command == registry().end()) throw std::logic_error("no subcommand " + name);
  CLI::App app{command->description, name};
  const std::function<void()> action = command->configure(app);
  std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());  // CLI11's order
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& error) {
    throw std::logic_error(fmt::format("knudsen {}: {}", name, error.what()));
  }
  std::ostringstream captured_out, captured_err;
  struct Restore {  // the streams restored, and what was captured kept, whatever happens
    std::streambuf* out_buffer;
    std::streambuf* err_buffer;
    std::ostringstream& captured_out;
    std::ostringstream& captured_err;
    std::string& out;
    std::string& err;
    ~Restore() {
      std::cout.rdbuf(out_buffer);
      std::cerr.rdbuf(err_buffer);
      out = captured_out.str();
      err = captured_err.str();
    }
  } restore{std::cout.rdbuf(captured_out.rdbuf()),
            std::cerr.rdbuf(captured_err.rdbuf()),
            captured_out,
            captured_err,
            out,
            err};
  action();
}

}  // namespace knudsen::cli

int main(int argc, char** argv) {
  using namespace knudsen;
  CLI::App app{
      "knudsen: kinetic theory of rapid granular flows — Navier–Stokes closures, their "
      "boundary-value "
      "problem, event-driven MD, and the Knudsen layer (Galvin, Hrenya & Wildman).\n"
      "Units: m = 1, L_x = 1, d = 1/(L/d), temperatures in units of T_C."};
  app.set_version_flag("--version", std::string("knudsen ") + knudsen::version);
  app.require_subcommand(1, 1);

  std::function<void()> action;
  std::string chosen;
  for (const auto& command : cli::commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    auto run = command.configure(*sub);
    sub->callback([&action, &chosen, run, name = command.name] {
      action = run;
      chosen = name;
    });
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }
  try {
    action();
  } catch (const cli::AgreedFailure& agreed) {
    // decided by all ranks together (cli/ranks.hpp): rank 0 speaks, every rank ends
    if (agreed.print) std::cerr << "knudsen " << chosen << ": " << agreed.failure.text << '\n';
    parallel::finalize();
    return agreed.failure.status;
  } catch (...) {
    const cli::Failure failure = cli::describe_failure(std::current_exception());
    parallel::Communicator* world = parallel::world_if_started();
    if (world && world->size() > 1) {
      // one rank failed while the others run or wait for it: say which, and end them all
      std::cerr << "knudsen " << chosen << " (rank " << world->rank() << " of " << world->size()
                << "): " << failure.text << '\n';
      world->abort(failure.status);
    }
    std::cerr << "knudsen " << chosen << ": " << failure.text << '\n';
    return failure.status;
  }
  parallel::finalize();
  return 0;
}
