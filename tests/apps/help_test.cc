// The command line as a whole: every subcommand documents an example, and
// usage errors exit with 2.
#include "tests/apps/cli_runner.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace stripeslam::testing {
namespace {

TEST(HelpTest, ListsTheSubcommands) {
  const std::vector<std::string> names = ListedSubcommands();
  EXPECT_NE(std::find(names.begin(), names.end(), "inspect"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "config"), names.end());
}

TEST(HelpTest, EverySubcommandHelpHasAnExample) {
  const std::vector<std::string> names = ListedSubcommands();
  std::vector<std::vector<std::string>> commands;
  for (const std::string& name : names) commands.push_back({name, "--help"});
  const std::vector<CliResult> helps = RunStripeslamBatch(commands);
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    const CliResult& help = helps[i];
    EXPECT_EQ(help.exit_code, 0) << name;
    EXPECT_NE(help.out.find("Example"), std::string::npos)
        << "stripeslam " << name << " --help has no example line:\n"
        << help.out;
  }
}

TEST(HelpTest, UsageErrorsExitWithTwo) {
  std::vector<std::vector<std::string>> commands = {
      {},
      {"no-such-command"},
      {"--threads", "0", "inspect", "x"},
      {"--threads", "many", "inspect", "x"}};
  const size_t first_flag_case = commands.size();
  const std::vector<std::string> names = ListedSubcommands();
  for (const std::string& name : names) {
    commands.push_back({name, "--no-such-flag"});
  }
  const std::vector<CliResult> results = RunStripeslamBatch(commands);
  for (size_t i = 0; i < first_flag_case; ++i) {
    EXPECT_EQ(results[i].exit_code, 2) << "case " << i;
  }
  for (size_t i = 0; i < names.size(); ++i) {
    const CliResult& result = results[first_flag_case + i];
    EXPECT_EQ(result.exit_code, 2) << names[i] << ": " << result.err;
    EXPECT_FALSE(result.err.empty()) << names[i];
  }
}

TEST(HelpTest, TopLevelHelpNamesTheGlobalFlags) {
  const CliResult help = RunStripeslam({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* flag : {"--quiet", "--threads", "--config"}) {
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace stripeslam::testing
