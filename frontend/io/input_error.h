#pragma once

#include <stdexcept>
#include <string>

namespace stripeslam {

// Bad external input: a file that is missing, malformed or inconsistent.
// Readers throw it with the file, the line (0 when not line-specific) and
// what to do; the apps catch it at the boundary and exit with code 1.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(Format(file, line, what)),
        file_(file),
        line_(line) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  static std::string Format(const std::string& file,
                            int line,
                            const std::string& what) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + what
                    : file + ": " + what;
  }
  std::string file_;
  int line_;
};

}  // namespace stripeslam
