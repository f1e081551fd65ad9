#pragma once

#include <string>
#include <utility>
#include <vector>

namespace stripeslam {

// What `stripeslam inspect` found in an input.
struct InspectSummary {
  std::string input;
  std::string kind;  // "recorded-run", "carmen-log", "pose-graph"
  std::vector<std::pair<std::string, std::string>> facts;  // name, value
  std::vector<std::string> problems;
  bool fatal = false;  // the input could not be read at all

  std::string ToText() const;
  std::string ToJson() const;
};

// Reads any supported input and summarizes it. Never throws for bad input:
// problems are listed (fatal ones set `fatal`).
InspectSummary InspectInput(const std::string& path);

}  // namespace stripeslam
