#include "frontend/util/progress.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace stripeslam {
namespace {
bool g_quiet = false;
}

void Progress::SetQuiet(bool quiet) { g_quiet = quiet; }

Progress::Progress(std::string label, size_t total, bool quiet)
    : label_(std::move(label)), total_(total) {
  const char* env = std::getenv("STRIPESLAM_QUIET");
  enabled_ = !quiet && !g_quiet && !(env && std::strcmp(env, "1") == 0);
  terminal_ = ::isatty(STDERR_FILENO) != 0;
  start_ = last_draw_ = std::chrono::steady_clock::now();
  if (enabled_ && !terminal_) {
    std::fprintf(stderr, "%s: %zu items\n", label_.c_str(), total_);
  }
}

Progress::~Progress() { Finish(); }

void Progress::Update(size_t done) {
  done_ = done;
  if (!enabled_ || !terminal_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) {
    return;
  }
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = total_ ? static_cast<double>(done) / total_ : 1.0;
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = '\0';
  std::fprintf(stderr,
               "\r%s [%s] %zu/%zu %.0f/s ETA %.0fs   ",
               label_.c_str(),
               bar,
               done,
               total_,
               rate,
               eta);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
          .count();
  if (terminal_) {
    Update(total_);
    std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr,
                 "%s: done, %zu items in %.1f s\n",
                 label_.c_str(),
                 done_,
                 elapsed);
  }
}

}  // namespace stripeslam
