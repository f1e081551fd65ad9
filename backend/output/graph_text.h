#pragma once

#include "frontend/io/pose_graph_file.h"

#include <string>

namespace stripeslam {

// graph.g2o text: VERTEX_SE2 id x y theta; EDGE_SE2 i j dx dy dtheta and
// the upper triangle of the information (I11 I12 I13 I22 I23 I33); FIX.
std::string FormatG2o(const PoseGraph2D& graph);

}  // namespace stripeslam
