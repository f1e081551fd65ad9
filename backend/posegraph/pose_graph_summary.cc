#include "backend/posegraph/pose_graph_summary.h"

#include "backend/posegraph/pose_graph_initialization.h"
#include "backend/posegraph/pose_graph_optimizer.h"

#include <cstdio>

namespace stripeslam {
namespace {

std::string FormatNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> InspectPoseGraphFile(
    const std::string& path, PoseGraphFileFormat format) {
  PoseGraphReadStats stats;
  const PoseGraph2D graph = ReadPoseGraphFile(path, &stats, format);
  const std::vector<int> ids = graph.AllIds();
  int loop_closures = 0;
  for (const PoseGraphEdge& edge : graph.edges) {
    loop_closures += edge.loop_closure ? 1 : 0;
  }
  std::vector<std::pair<std::string, std::string>> facts;
  facts.push_back({"format", stats.format});
  facts.push_back({"vertex lines", std::to_string(stats.vertex_lines)});
  facts.push_back({"has vertex lines", stats.vertex_lines > 0 ? "yes" : "no"});
  facts.push_back({"vertices", std::to_string(ids.size())});
  if (!ids.empty()) {
    facts.push_back(
        {"vertex ids",
         std::to_string(ids.front()) + ".." + std::to_string(ids.back())});
  }
  facts.push_back({"edges", std::to_string(graph.edges.size())});
  facts.push_back(
      {"sequential edges", std::to_string(graph.edges.size() - loop_closures)});
  facts.push_back({"loop closures", std::to_string(loop_closures)});
  facts.push_back({"fixed vertices", std::to_string(graph.fixed.size())});
  facts.push_back({"skipped lines", std::to_string(stats.skipped_lines)});
  // FIX'd vertices plus one per connected component without a FIX: more
  // than one on an unFIX'd file means the graph falls apart in pieces.
  facts.push_back(
      {"gauge anchors", std::to_string(GaugeAnchors(graph).size())});
  if (!ids.empty() && graph.vertices.size() == ids.size()) {
    facts.push_back(
        {"chi2 of the file's poses", FormatNumber(Chi2Cost(graph))});
    facts.push_back(
        {"chordal cost of the file's poses", FormatNumber(ChordalCost(graph))});
  } else if (stats.vertex_lines > 0) {
    facts.push_back({"vertices without a pose",
                     std::to_string(ids.size() - graph.vertices.size())});
  }
  return facts;
}

}  // namespace stripeslam
