#pragma once

#include <string>

namespace stripeslam {

// Writes `contents` to `path` whole or not at all: into a temporary file in
// the same folder, flushed, then renamed over `path`. Throws
// std::runtime_error naming the path when the folder is not writable.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Creates a folder and its parents; throws std::runtime_error on failure.
void MakeDirectories(const std::string& path);

}  // namespace stripeslam
