#include "frontend/io/atomic_file.h"

#include "frontend/io/input_error.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace stripeslam {

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temporary =
      path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    // An unwritable or wrong output path is the user's to fix: InputError
    // (a std::runtime_error) names it and maps to exit code 1.
    if (!out) {
      throw InputError(
          path, 0, "cannot write here (no such folder or not writable)");
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw std::runtime_error("failed writing " + temporary + " (disk full?)");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::remove(temporary.c_str());
    throw InputError(
        path,
        0,
        "cannot write here: " + error.message() + " (is it a folder?)");
  }
}

void MakeDirectories(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) {
    throw InputError(
        path,
        0,
        "cannot create this folder: " + error.message() + " (is it a file?)");
  }
}

}  // namespace stripeslam
