#include "backend/output/graph_text.h"

#include "backend/output/text_format.h"

namespace stripeslam {

std::string FormatG2o(const PoseGraph2D& graph) {
  std::string out;
  for (const auto& [id, pose] : graph.vertices) {
    out += "VERTEX_SE2 " + std::to_string(id) + " " + FormatDouble(pose.x) +
           " " + FormatDouble(pose.y) + " " + FormatDouble(pose.theta) + "\n";
  }
  for (int id : graph.fixed) out += "FIX " + std::to_string(id) + "\n";
  for (const PoseGraphEdge& edge : graph.edges) {
    out += "EDGE_SE2 " + std::to_string(edge.from) + " " +
           std::to_string(edge.to) + " " + FormatDouble(edge.measurement.x) +
           " " + FormatDouble(edge.measurement.y) + " " +
           FormatDouble(edge.measurement.theta);
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        out += " " + FormatDouble(edge.information(r, c));
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace stripeslam
