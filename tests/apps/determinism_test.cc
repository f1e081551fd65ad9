// The same input with --threads 1 gives byte-identical outputs.
#include "frontend/io/carmen_log.h"
#include "tests/apps/cli_runner.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace stripeslam::testing {
namespace {

namespace fs = std::filesystem;

bool Listed(const std::string& name) {
  const std::vector<std::string> names = ListedSubcommands();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// A noisy square loop of `n` poses with odometry and loop edges; the noise
// comes from a fixed LCG.
std::string NoisyLoopG2o(int n) {
  uint64_t state = 12345;
  auto noise = [&state]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5) * 0.1;
  };
  std::ostringstream g2o;
  g2o.precision(17);
  double x = 0, y = 0, theta = 0;
  for (int i = 0; i < n; ++i) {
    g2o << "VERTEX_SE2 " << i << " " << x << " " << y << " " << theta << "\n";
    const bool corner = i % 10 == 9;
    const double dtheta = (corner ? M_PI / 2 : 0) + noise();
    const double dx = 1 + noise();
    x += dx * std::cos(theta);
    y += dx * std::sin(theta);
    theta += dtheta;
    if (i + 1 < n) {
      g2o << "EDGE_SE2 " << i << " " << i + 1 << " 1 0 "
          << (corner ? M_PI / 2 : 0) << " 100 0 0 100 0 1000\n";
    }
    if (i >= 40) {
      g2o << "EDGE_SE2 " << i - 40 << " " << i << " 0 0 0 50 0 0 50 0 500\n";
    }
  }
  return g2o.str();
}

// Every output file of a folder with its bytes, except the ones that
// record wall time.
std::map<std::string, uint64_t> ComparableOutputs(const std::string& folder) {
  std::map<std::string, uint64_t> hashes = HashTree(folder);
  for (auto it = hashes.begin(); it != hashes.end();) {
    const std::string name = fs::path(it->first).filename().string();
    if (name == "report.json" || name == "report.html") {
      it = hashes.erase(it);
    } else {
      ++it;
    }
  }
  return hashes;
}

TEST(DeterminismTest, OptimizeTwiceGivesTheSameBytes) {
  if (!Listed("optimize")) GTEST_SKIP() << "no optimize command yet";
  const std::string folder = TemporaryFolder("determinism_optimize");
  const std::string input = folder + "/loop.g2o";
  WriteFile(input, NoisyLoopG2o(60));
  std::string outputs[2];
  for (int run = 0; run < 2; ++run) {
    const std::string out = folder + "/out" + std::to_string(run) + ".g2o";
    const CliResult result =
        RunStripeslam({"--threads", "1", "optimize", input, "--out", out});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    outputs[run] = ReadFile(out);
  }
  EXPECT_FALSE(outputs[0].empty());
  EXPECT_EQ(outputs[0], outputs[1]);
}

// The first laser messages of a real CARMEN log, as a plain log.
std::string CarmenPrefix(const std::string& path, int scans) {
  const std::string text = ReadMaybeCompressedFile(path);
  std::istringstream lines(text);
  std::string line, prefix;
  int count = 0;
  while (count < scans && std::getline(lines, line)) {
    if (line.rfind("FLASER", 0) == 0) ++count;
    prefix += line + "\n";
  }
  return prefix;
}

TEST(DeterminismTest, SmoothTwiceGivesTheSameBytes) {
  if (!Listed("smooth")) GTEST_SKIP() << "no smooth command yet";
  const std::string log =
      "../shared/data/radish-corrected/intel-corrected.log.gz";
  if (!fs::exists(log)) GTEST_SKIP() << "../shared/data not present";
  const std::string folder = TemporaryFolder("determinism_smooth");
  const std::string input = folder + "/intel-prefix.log";
  WriteFile(input, CarmenPrefix(log, 60));
  std::map<std::string, uint64_t> outputs[2];
  for (int run = 0; run < 2; ++run) {
    const std::string out = folder + "/out" + std::to_string(run);
    const CliResult result =
        RunStripeslam({"--threads", "1", "smooth", input, "--out", out});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    outputs[run] = ComparableOutputs(out);
  }
  EXPECT_TRUE(outputs[0].count("trajectory.csv"));
  EXPECT_EQ(outputs[0], outputs[1]);
}

}  // namespace
}  // namespace stripeslam::testing
