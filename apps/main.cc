// stripeslam: batch SLAM smoothing for camera + line-laser robots.
#include "apps/command_registry.h"
#include "frontend/util/progress.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

int main(int argc, char** argv) {
  using namespace stripeslam;
  CLI::App app{
      "stripeslam: batch SLAM smoother for camera + line-laser robots.\n"
      "Example: stripeslam smooth data/runs/sample --out /tmp/sample-out"};
  app.require_subcommand(1);
  GlobalOptions* globals = MutableGlobals();
  app.add_flag("-q,--quiet", globals->quiet, "No progress output");
  app.add_option("--threads", globals->threads, "Worker threads (default 1)")
      ->check(CLI::Range(1, 256));
  app.add_option("--config",
                 globals->config_file,
                 "YAML file of options (see stripeslam config --defaults)");

  auto& registry = CommandRegistry();
  std::sort(registry.begin(), registry.end(), [](const auto& a, const auto& b) {
    return a.name < b.name;
  });
  std::map<CLI::App*, CommandRunner> runners;
  for (const auto& command : registry) {
    // The factory adds the subcommand; find it as the newest one.
    CommandRunner runner = command.factory(&app);
    runners[app.get_subcommands({}).back()] = std::move(runner);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  Progress::SetQuiet(globals->quiet);
  for (CLI::App* sub : app.get_subcommands()) {
    auto it = runners.find(sub);
    if (it != runners.end()) return RunGuarded(it->second);
  }
  return kExitUsage;
}
