#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace stripeslam::testing {

// What one run of the `stripeslam` binary did.
struct CliResult {
  int exit_code = -1;  // -1 when it did not exit normally (a crash)
  std::string out, err;
};

// The binary under test, from STRIPESLAM_BINARY (set by stripeslam_add_test).
std::string StripeslamBinary();

// Runs `stripeslam ARGS` (each argument shell-quoted) with stdout and stderr
// captured, STRIPESLAM_QUIET=1 and no terminal.
CliResult RunStripeslam(const std::vector<std::string>& args);

// Runs every command line of `commands` as RunStripeslam does, several at
// a time (each is its own process with its own files; the results come
// back in the order given, whatever order the processes finish in).
// STRIPESLAM_TEST_JOBS=N sets how many at a time (default 2 to 4).
std::vector<CliResult> RunStripeslamBatch(
    const std::vector<std::vector<std::string>>& commands);

// The subcommands listed by `stripeslam --help`.
std::vector<std::string> ListedSubcommands();

// Relative path -> content hash of every file under `path` (a file or a
// folder, recursively); empty when absent. Used to check that an input is
// left untouched and that a failed command left no output.
std::map<std::string, uint64_t> HashTree(const std::string& path);

// Writes `contents` to `path`, creating parent folders.
void WriteFile(const std::string& path, const std::string& contents);
std::string ReadFile(const std::string& path);

// `size` bytes of seeded junk: printable text with newlines when `text`,
// else arbitrary bytes.
std::string Junk(size_t size, uint64_t seed, bool text);

// Whether the process can read a file after chmod 000 (root can).
bool ChmodDeniesReads(const std::string& scratch_folder);

}  // namespace stripeslam::testing
