#include "tests/apps/cli_runner.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace stripeslam::testing {
namespace {

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

// FNV-1a over a file's bytes, read in blocks: the 50 MB inputs of the
// huge-junk cases are hashed twice each, so this must not copy them.
uint64_t HashFile(const std::string& path) {
  uint64_t hash = 1469598103934665603ull;
  std::ifstream in(path, std::ios::binary);
  std::vector<char> block(1 << 20);
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const std::streamsize count = in.gcount();
    for (std::streamsize i = 0; i < count; ++i) {
      hash = (hash ^ static_cast<unsigned char>(block[i])) * 1099511628211ull;
    }
  }
  return hash;
}

}  // namespace

std::string StripeslamBinary() {
  const char* binary = std::getenv("STRIPESLAM_BINARY");
  if (binary == nullptr || *binary == '\0') {
    throw std::runtime_error("STRIPESLAM_BINARY is not set (run via ctest)");
  }
  return binary;
}

CliResult RunStripeslam(const std::vector<std::string>& args) {
  static std::atomic<int> counter{0};
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() /
      ("stripeslam_cli_" + std::to_string(::getpid()) + "_" +
       std::to_string(counter++));
  std::string command = "STRIPESLAM_QUIET=1 " + ShellQuote(StripeslamBinary());
  for (const std::string& arg : args) command += " " + ShellQuote(arg);
  command += " </dev/null >" + ShellQuote(scratch.string() + ".out") + " 2>" +
             ShellQuote(scratch.string() + ".err");
  const int status = std::system(command.c_str());
  CliResult result;
  // The shell reports a signal-killed child as 128 + signal.
  if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) < 128) {
    result.exit_code = WEXITSTATUS(status);
  }
  result.out = ReadFile(scratch.string() + ".out");
  result.err = ReadFile(scratch.string() + ".err");
  std::filesystem::remove(scratch.string() + ".out");
  std::filesystem::remove(scratch.string() + ".err");
  return result;
}

std::vector<CliResult> RunStripeslamBatch(
    const std::vector<std::vector<std::string>>& commands) {
  std::vector<CliResult> results(commands.size());
  // Most of a case is the binary's start-up (~150 shared libraries), so a
  // few at a time pay off even on two cores.
  size_t workers = std::min<size_t>(
      commands.size(),
      std::clamp<size_t>(std::thread::hardware_concurrency(), 2, 4));
  // STRIPESLAM_TEST_JOBS=N overrides (1: one at a time, for timing).
  if (const char* jobs = std::getenv("STRIPESLAM_TEST_JOBS")) {
    workers = std::clamp<size_t>(std::strtoul(jobs, nullptr, 10), 1, 16);
  }
  std::atomic<size_t> next{0};
  auto work = [&]() {
    for (size_t i = next++; i < commands.size(); i = next++) {
      results[i] = RunStripeslam(commands[i]);
    }
  };
  std::vector<std::thread> threads;
  for (size_t k = 0; k < workers; ++k) threads.emplace_back(work);
  for (std::thread& thread : threads) thread.join();
  return results;
}

std::vector<std::string> ListedSubcommands() {
  static std::vector<std::string> cached;
  if (!cached.empty()) return cached;
  const CliResult help = RunStripeslam({"--help"});
  std::vector<std::string> names;
  std::istringstream lines(help.out);
  std::string line;
  bool in_list = false;
  while (std::getline(lines, line)) {
    if (line.rfind("Subcommands:", 0) == 0 ||
        line.rfind("SUBCOMMANDS:", 0) == 0) {
      in_list = true;
      continue;
    }
    if (!in_list) continue;
    if (line.size() < 3 || line[0] != ' ') {
      if (!line.empty()) in_list = false;
      continue;
    }
    std::istringstream words(line);
    std::string name;
    words >> name;
    // Continuation lines of a long description are indented further.
    if (line.find_first_not_of(' ') <= 4 && !name.empty()) {
      names.push_back(name);
    }
  }
  cached = names;
  return names;
}

std::map<std::string, uint64_t> HashTree(const std::string& path) {
  std::map<std::string, uint64_t> hashes;
  std::error_code error;
  if (std::filesystem::is_regular_file(path, error)) {
    hashes["."] = HashFile(path);
    return hashes;
  }
  if (!std::filesystem::is_directory(path, error)) return hashes;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(path, error)) {
    const std::string relative =
        std::filesystem::relative(entry.path(), path).string();
    if (entry.is_regular_file()) {
      hashes[relative] = HashFile(entry.path().string());
    } else {
      hashes[relative + "/"] = 0;
    }
  }
  return hashes;
}

void WriteFile(const std::string& path, const std::string& contents) {
  const std::filesystem::path parent =
      std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  if (size <= 0) return "";
  std::string contents(static_cast<size_t>(size), '\0');
  in.seekg(0);
  in.read(contents.data(), size);
  contents.resize(static_cast<size_t>(in.gcount()));
  return contents;
}

std::string Junk(size_t size, uint64_t seed, bool text) {
  std::string bytes(size, '\0');
  uint64_t state = seed * 6364136223846793005ull + 1442695040888963407ull;
  for (size_t i = 0; i < size; ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const unsigned value = static_cast<unsigned>(state >> 33);
    if (text) {
      bytes[i] = (value % 61 == 0) ? '\n' : static_cast<char>(' ' + value % 95);
    } else {
      bytes[i] = static_cast<char>(value & 0xff);
    }
  }
  return bytes;
}

bool ChmodDeniesReads(const std::string& scratch_folder) {
  const std::string probe = scratch_folder + "/chmod_probe";
  WriteFile(probe, "x");
  ::chmod(probe.c_str(), 0);
  std::ifstream in(probe);
  const bool denied = !in.good();
  ::chmod(probe.c_str(), 0644);
  std::filesystem::remove(probe);
  return denied;
}

}  // namespace stripeslam::testing
