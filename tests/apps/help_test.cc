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
  for (const std::string& name : ListedSubcommands()) {
    const CliResult help = RunStripeslam({name, "--help"});
    EXPECT_EQ(help.exit_code, 0) << name;
    EXPECT_NE(help.out.find("Example"), std::string::npos)
        << "stripeslam " << name << " --help has no example line:\n"
        << help.out;
  }
}

TEST(HelpTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(RunStripeslam({}).exit_code, 2);
  EXPECT_EQ(RunStripeslam({"no-such-command"}).exit_code, 2);
  EXPECT_EQ(RunStripeslam({"--threads", "0", "inspect", "x"}).exit_code, 2);
  EXPECT_EQ(RunStripeslam({"--threads", "many", "inspect", "x"}).exit_code, 2);
  for (const std::string& name : ListedSubcommands()) {
    const CliResult result = RunStripeslam({name, "--no-such-flag"});
    EXPECT_EQ(result.exit_code, 2) << name << ": " << result.err;
    EXPECT_FALSE(result.err.empty()) << name;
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
