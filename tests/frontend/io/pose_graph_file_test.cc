#include "frontend/io/pose_graph_file.h"

#include "frontend/io/input_error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::string WriteText(const std::string& name, const std::string& text) {
  // One folder per process: ctest runs this binary's tests in parallel
  // processes, and two of them writing one shared bad.g2o read each other's.
  const fs::path folder =
      fs::temp_directory_path() /
      ("stripeslam-pose-graph-file-test-" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const std::string path = (folder / name).string();
  std::ofstream(path) << text;
  return path;
}

// The line number an InputError names, or -1 when nothing is thrown.
int ErrorLine(const std::string& text,
              PoseGraphFileFormat format = PoseGraphFileFormat::kAuto) {
  try {
    ReadPoseGraphFile(WriteText("bad.g2o", text), nullptr, format);
  } catch (const InputError& error) {
    return error.line();
  }
  return -1;
}

TEST(ReadPoseGraphFile, ReadsG2oWithFullInformationAndSkipsUnknownTags) {
  const std::string path =
      WriteText("a.g2o",
                "# a comment\n"
                "VERTEX_SE2 0 0 0 0\n"
                "VERTEX_SE2 1 1.5 -0.25 0.5\n"
                "VERTEX_XY 7 1 2\n"
                "\n"
                "EDGE_SE2 0 1 1.5 -0.25 0.5 10 1 2 20 3 30\n"
                "EDGE_SE2 3 1 0.1 0.2 0.3 1 0 0 1 0 1\n"
                "FIX 0\n");
  PoseGraphReadStats stats;
  const PoseGraph2D graph = ReadPoseGraphFile(path, &stats);
  EXPECT_EQ(stats.format, "g2o");
  EXPECT_EQ(stats.vertex_lines, 2);
  EXPECT_EQ(stats.edge_lines, 2);
  EXPECT_EQ(stats.skipped_lines, 2);  // the comment and VERTEX_XY
  ASSERT_EQ(graph.vertices.size(), 2u);
  EXPECT_DOUBLE_EQ(graph.vertices.at(1).y, -0.25);
  ASSERT_EQ(graph.edges.size(), 2u);
  const Eigen::Matrix3d& info = graph.edges[0].information;
  EXPECT_EQ(info(0, 0), 10);
  EXPECT_EQ(info(0, 1), 1);
  EXPECT_EQ(info(1, 0), 1);
  EXPECT_EQ(info(0, 2), 2);
  EXPECT_EQ(info(1, 1), 20);
  EXPECT_EQ(info(1, 2), 3);
  EXPECT_EQ(info(2, 1), 3);
  EXPECT_EQ(info(2, 2), 30);
  EXPECT_FALSE(graph.edges[0].loop_closure);
  EXPECT_TRUE(graph.edges[1].loop_closure);
  EXPECT_EQ(graph.edges[1].line, 7);
  EXPECT_EQ(graph.fixed, std::set<int>({0}));
  EXPECT_EQ(graph.AllIds(), std::vector<int>({0, 1, 3}));
}

TEST(ReadPoseGraphFile, ReadsToroInformationOrder) {
  // TORO: I11 I12 I22 I33 I13 I23.
  const PoseGraph2D graph = ReadPoseGraphFile(WriteText(
      "a.graph", "VERTEX2 0 0 0 0\nEDGE2 0 1 1 0 0 10 1 20 30 2 3\n"));
  ASSERT_EQ(graph.edges.size(), 1u);
  Eigen::Matrix3d expected;
  expected << 10, 1, 2, 1, 20, 3, 2, 3, 30;
  EXPECT_EQ(graph.edges[0].information, expected);
}

TEST(ReadPoseGraphFile, ReadsIsamSquareRootInformation) {
  const std::string text =
      "ODOMETRY 0 1 1 0 0 2 0.5 0.1 3 0.2 4\nLANDMARK 1 5 1 1 1 0 1\n";
  PoseGraphReadStats stats;
  const PoseGraph2D graph = ReadPoseGraphFile(WriteText("a.txt", text), &stats);
  EXPECT_EQ(stats.format, "isam");
  EXPECT_EQ(stats.skipped_lines, 1);
  ASSERT_EQ(graph.edges.size(), 1u);
  Eigen::Matrix3d r;
  r << 2, 0.5, 0.1, 0, 3, 0.2, 0, 0, 4;
  EXPECT_TRUE(graph.edges[0].information.isApprox(r.transpose() * r, 1e-15));
  // EDGE2 lines of an iSAM file need the format named.
  const std::string edge2 = "EDGE2 0 1 1 0 0 50 0 0 50 0 100\n";
  EXPECT_EQ(ErrorLine(edge2), 1);  // as TORO, I22 = 0: not definite
  EXPECT_EQ(ErrorLine(edge2, PoseGraphFileFormat::kIsam), -1);
}

TEST(ReadPoseGraphFile, RejectsMalformedLinesWithTheirLineNumber) {
  const std::string good = "VERTEX_SE2 0 0 0 0\n";
  EXPECT_EQ(ErrorLine(good + "VERTEX_SE2 1 0 0\n"), 2);
  EXPECT_EQ(ErrorLine(good + "VERTEX_SE2 1 0 0 0 9\n"), 2);
  EXPECT_EQ(ErrorLine(good + "VERTEX_SE2 1 nan 0 0\n"), 2);
  EXPECT_EQ(ErrorLine(good + "VERTEX_SE2 1 0 inf 0\n"), 2);
  EXPECT_EQ(ErrorLine(good + "VERTEX_SE2 x 0 0 0\n"), 2);
  EXPECT_EQ(ErrorLine(good + "VERTEX_SE2 0 1 1 1\n"), 2);  // duplicate
  EXPECT_EQ(ErrorLine(good + "\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0\n"), 3);
  EXPECT_EQ(ErrorLine(good + "EDGE_SE2 0 0 1 0 0 1 0 0 1 0 1\n"), 2);
  EXPECT_EQ(ErrorLine(good + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 -1\n"), 2);
  EXPECT_EQ(ErrorLine(good + "EDGE_SE2 0 1 1 0 0 1 2 0 1 0 1\n"), 2);
  EXPECT_EQ(ErrorLine(good + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 NaN\n"), 2);
  EXPECT_EQ(ErrorLine(good + "EDGE2 0 1 1 0 0 1 0 1 1 0\n"), 2);
  EXPECT_EQ(ErrorLine(good + "FIX\n"), 2);
  EXPECT_EQ(ErrorLine(good + "FIX 4\n"), 0);  // names no vertex
  EXPECT_EQ(ErrorLine(good + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"), -1);
  EXPECT_THROW(ReadPoseGraphFile("/nonexistent/graph.g2o"), InputError);
}

TEST(WriteG2oFile, RoundTripsAtFullPrecision) {
  PoseGraph2D graph;
  graph.vertices[0] = SE2d(0.1, 1.0 / 3.0, -2.0 / 7.0);
  graph.vertices[5] = SE2d(1e-17, -123456.789012345678, 3.14159);
  PoseGraphEdge edge;
  edge.from = 0;
  edge.to = 5;
  edge.measurement = SE2d(1.0 / 9.0, 2e-9, 0.7);
  edge.information << 10.0 / 3.0, 0.1, 0.2, 0.1, 7.0, -0.3, 0.2, -0.3, 99.5;
  graph.edges.push_back(edge);
  graph.fixed.insert(5);
  const std::string path = WriteText("unused.g2o", "");
  WriteG2oFile(graph, path);
  const PoseGraph2D read = ReadPoseGraphFile(path);
  ASSERT_EQ(read.vertices.size(), 2u);
  for (const auto& [id, pose] : graph.vertices) {
    EXPECT_EQ(read.vertices.at(id).x, pose.x);
    EXPECT_EQ(read.vertices.at(id).y, pose.y);
    EXPECT_EQ(read.vertices.at(id).theta, pose.theta);
  }
  ASSERT_EQ(read.edges.size(), 1u);
  EXPECT_EQ(read.edges[0].measurement.x, edge.measurement.x);
  EXPECT_EQ(read.edges[0].measurement.y, edge.measurement.y);
  EXPECT_EQ(read.edges[0].information, edge.information);
  EXPECT_TRUE(read.edges[0].loop_closure);
  EXPECT_EQ(read.fixed, graph.fixed);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

struct SharedGraph {
  const char* path;
  int vertices, edges, vertex_lines;
  const char* format;
};

TEST(ReadPoseGraphFile, ReadsEverySharedGraph) {
  const std::string root = "../shared/data/";
  if (!fs::exists(root)) GTEST_SKIP() << "../shared/data not present";
  const SharedGraph graphs[] = {
      {"posegraph-2d-sesync/intel.g2o", 1728, 2512, 1728, "g2o"},
      {"posegraph-2d-sesync/CSAIL.g2o", 1045, 1172, 0, "g2o"},
      {"posegraph-2d-sesync/manhattan.g2o", 3500, 5453, 0, "g2o"},
      {"posegraph-2d-sesync/city10000.g2o", 10000, 20687, 10000, "g2o"},
      {"posegraph-2d-sesync/kitti_00.g2o", 4541, 4677, 0, "g2o"},
      {"posegraph-2d-carlone/CSAIL_P_toro.graph", 1045, 1172, 1045, "toro"},
      {"posegraph-2d-carlone/INTEL_P_toro.graph", 1228, 1505, 1228, "toro"},
      {"posegraph-2d-carlone/M3500_P_toro.graph", 3500, 5453, 3500, "toro"},
      {"posegraph-2d-carlone/input_INTEL_g2o.g2o", 1228, 1483, 1228, "g2o"},
      {"gtsam-2d-examples/w100.graph", 100, 300, 100, "toro"},
      {"gtsam-2d-examples/example.graph", 95, 94, 95, "toro"},
      {"gtsam-2d-examples/pose2example.txt", 11, 12, 11, "g2o"},
      {"isam-2d/manhattanOlson3500.txt", 3500, 5598, 0, "isam"},
  };
  for (const SharedGraph& expected : graphs) {
    const std::string path = root + expected.path;
    if (!fs::exists(path)) continue;
    SCOPED_TRACE(path);
    PoseGraphReadStats stats;
    const PoseGraph2D graph = ReadPoseGraphFile(path, &stats);
    EXPECT_EQ(static_cast<int>(graph.AllIds().size()), expected.vertices);
    EXPECT_EQ(static_cast<int>(graph.edges.size()), expected.edges);
    EXPECT_EQ(stats.vertex_lines, expected.vertex_lines);
    EXPECT_EQ(stats.format, expected.format);
  }
  // The iSAM city10000 has EDGE2 lines only: it reads as iSAM when told.
  const std::string city = root + "isam-2d/city10000.txt";
  if (fs::exists(city)) {
    EXPECT_THROW(ReadPoseGraphFile(city), InputError);
    const PoseGraph2D graph =
        ReadPoseGraphFile(city, nullptr, PoseGraphFileFormat::kIsam);
    EXPECT_EQ(graph.edges.size(), 20687u);
    EXPECT_DOUBLE_EQ(graph.edges[0].information(2, 2), 100.0 * 100.0);
  }
}

}  // namespace
}  // namespace stripeslam
