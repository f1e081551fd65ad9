#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace stripeslam::fuzz {

// The readers take paths: each input goes to one temporary file per
// process (same name every time, so nothing piles up in /tmp).
inline std::string WriteInputFile(const uint8_t* data,
                                  size_t size,
                                  const std::string& suffix) {
  const std::string path =
      "/tmp/stripeslam_fuzz_" + std::to_string(::getpid()) + suffix;
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) __builtin_trap();
  std::fclose(file);
  return path;
}

}  // namespace stripeslam::fuzz
