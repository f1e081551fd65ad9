#pragma once

#include "frontend/io/pose_graph_file.h"

#include <string>
#include <utility>
#include <vector>

namespace stripeslam {

// Facts about a 2D pose-graph file for `stripeslam inspect`: format, vertex
// lines, vertices, edges, loop closures, FIX'd vertices, skipped lines,
// gauge anchors (one per connected component), whether it has vertex lines
// (edge-only files need an initialization) and the chi2 / chordal cost of the
// file's poses when it has them. Throws InputError (from the reader) for a
// malformed file.
std::vector<std::pair<std::string, std::string>> InspectPoseGraphFile(
    const std::string& path,
    PoseGraphFileFormat format = PoseGraphFileFormat::kAuto);

}  // namespace stripeslam
