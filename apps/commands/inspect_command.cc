// stripeslam inspect INPUT: a summary of a run folder, CARMEN log or g2o
// file: counts, time span, rates and the problems found.
#include "apps/command_registry.h"
#include "apps/inspect_input.h"

#include <cstdio>
#include <filesystem>

namespace stripeslam {
namespace {

CommandRunner AddInspect(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "inspect",
      "Summarize an input: a recorded-run folder, a CARMEN log (.log/.clf, "
      "plain, .gz or .bz2) or a 2D pose graph (.g2o, TORO .graph).\n"
      "Example: stripeslam inspect data/runs/sample");
  auto input = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("INPUT", *input, "Run folder, log or graph file")->required();
  sub->add_flag("--json", *json, "Print the summary as JSON");
  return [input, json]() {
    const InspectSummary summary = InspectInput(*input);
    std::printf("%s", (*json ? summary.ToJson() : summary.ToText()).c_str());
    if (summary.fatal) {
      for (const auto& problem : summary.problems) {
        std::fprintf(stderr, "stripeslam: error: %s\n", problem.c_str());
      }
      return kExitBadInput;
    }
    return kExitOk;
  };
}

const CommandRegistration kRegistration("inspect", AddInspect);

}  // namespace
}  // namespace stripeslam
