#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace stripeslam {

// Exit codes of every subcommand (docs/config.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 1,
  kExitUsage = 2,
  kExitInternal = 3,
};

// A subcommand adds itself to the CLI11 app and returns the function that
// runs it once the command line is parsed.
using CommandRunner = std::function<int()>;
using CommandFactory = std::function<CommandRunner(CLI::App* parent)>;

// Registers a subcommand at static-initialisation time; main() sorts them
// by name so --help lists them in a stable order.
struct CommandRegistration {
  CommandRegistration(const std::string& name, CommandFactory factory);
};

struct RegisteredCommand {
  std::string name;
  CommandFactory factory;
};
std::vector<RegisteredCommand>& CommandRegistry();

// Runs `body`, turning the project's error types into exit codes with a
// one-line message on stderr: InputError -> 1, anything else -> 3.
int RunGuarded(const std::function<int()>& body);

// Options every command shares (set from the top-level flags).
struct GlobalOptions {
  bool quiet = false;
  int threads = 1;
  std::string config_file;
};
const GlobalOptions& Globals();
GlobalOptions* MutableGlobals();

}  // namespace stripeslam
