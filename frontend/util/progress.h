#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace stripeslam {

// Progress of a long loop on stderr. On a terminal: a bar with a rate and
// ETA, redrawn at most ten times a second. Otherwise (logs, CI): one line at
// the start and one at the end. Silent when `quiet` or STRIPESLAM_QUIET=1.
class Progress {
 public:
  Progress(std::string label, size_t total, bool quiet = false);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Update(size_t done);
  void Finish();

  // Global switch set by the command line's --quiet.
  static void SetQuiet(bool quiet);

 private:
  std::string label_;
  size_t total_;
  bool enabled_;
  bool terminal_;
  bool finished_ = false;
  size_t done_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace stripeslam
