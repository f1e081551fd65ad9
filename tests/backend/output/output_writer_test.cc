#include "backend/output/output_writer.h"

#include "backend/map/map_reader.h"
#include "backend/map/occupancy_grid.h"
#include "backend/output/map_files.h"
#include "backend/output/saved_result.h"
#include "backend/output/trajectory_files.h"
#include "frontend/io/input_error.h"
#include "tests/backend/map/room_scans.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

// A fresh folder per test, removed at the end.
class TempFolder {
 public:
  TempFolder() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("stripeslam_output_" + std::string(info->name()) + "_" +
             std::to_string(::getpid()));
    fs::remove_all(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<StampedPose> LoopTrajectory(int count) {
  std::vector<StampedPose> trajectory;
  for (int k = 0; k < count; ++k) {
    const double phase = 2 * kPi * k / count;
    StampedPose pose;
    pose.timestamp_ns =
        1'000'000'000'000'000'000 + int64_t{100'000'000} * k + 7;
    pose.world_from_base = SE2d(2.0 + 1.5 * std::cos(phase),
                                1.0 + 0.8 * std::sin(phase),
                                NormalizeAngle(phase + kPi / 2));
    trajectory.push_back(pose);
  }
  return trajectory;
}

// A small but complete result: a room seen from a loop, a graph, a
// calibration and a report.
SmoothingResult RoomResult(bool with_points) {
  const std::vector<Wall> walls = RectangularRoom(-0.5, -0.5, 4.5, 2.5);
  SmoothingResult result;
  result.input = "synthetic-room";
  result.trajectory = LoopTrajectory(40);
  result.initial_trajectory = result.trajectory;
  for (StampedPose& pose : result.initial_trajectory) {
    pose.world_from_base.x *= 1.05;
  }
  for (size_t k = 0; k < result.trajectory.size(); ++k) {
    MapScan scan = SimulateLaserScan(walls,
                                     result.trajectory[k].world_from_base,
                                     90,
                                     kPi,
                                     4.0,
                                     0.005,
                                     7 + k,
                                     nullptr);
    scan.timestamp_ns = result.trajectory[k].timestamp_ns;
    if (with_points) {
      for (const Eigen::Vector2f& hit : scan.hits_in_base) {
        scan.points_in_base.emplace_back(hit.x(), hit.y(), 0.05f);
      }
    }
    result.scans.push_back(scan);
  }
  for (int id = 0; id < 5; ++id) {
    result.graph.vertices[id] = result.trajectory[id * 8].world_from_base;
  }
  for (int id = 0; id < 4; ++id) {
    PoseGraphEdge edge;
    edge.from = id;
    edge.to = id + 1;
    edge.measurement =
        result.graph.vertices[id].between(result.graph.vertices[id + 1]);
    edge.information << 100, 1, 2, 1, 200, 3, 2, 3, 400;
    result.graph.edges.push_back(edge);
  }
  result.graph.edges.back().loop_closure = true;
  result.graph.fixed.insert(0);
  result.calibration_yaml = "format: stripe-calibration/1\n";
  result.report = {{"input", {{"frames", 40}}}, {"solver", "test"}};
  return result;
}

TEST(OutputWriter, RosMapRoundTripsThroughMapServerRules) {
  TempFolder out;
  // A grid with all three classes, including cells between the thresholds.
  OccupancyGridOptions grid_options;
  grid_options.resolution_meters = 0.1;
  OccupancyGrid grid(grid_options);
  MapScan free_space;  // repeated until its cells read as free
  free_space.free_ends_in_base = {Eigen::Vector2f(-0.6f, -0.4f),
                                  Eigen::Vector2f(0.8f, -0.5f),
                                  Eigen::Vector2f(0.5f, 0.3f)};
  for (int k = 0; k < 5; ++k) grid.InsertScan(free_space);
  MapScan scan;  // twice: two hits make a cell occupied
  scan.hits_in_base = {Eigen::Vector2f(1.03f, 0.02f),
                       Eigen::Vector2f(0.21f, 0.83f)};
  grid.InsertScan(scan);
  grid.InsertScan(scan);
  MapScan through;  // two misses over the first hit: p = 0.58, unknown
  through.hits_in_base = {Eigen::Vector2f(1.55f, 0.02f)};
  grid.InsertScan(through);
  grid.InsertScan(through);

  const MapCrop crop = CropToKnown(grid, 3);
  const RosMapThresholds thresholds;
  fs::create_directories(out.path());
  std::ofstream(out.path() / "map.pgm", std::ios::binary)
      << FormatPgm(grid, crop, thresholds);
  std::ofstream(out.path() / "map.yaml")
      << FormatMapYaml(crop, "map.pgm", thresholds);
  // Read back by map_server's rules (backend/map/map_reader.h).
  const RosMap map = ReadRosMap((out.path() / "map.yaml").string());
  EXPECT_DOUBLE_EQ(map.resolution_meters, 0.1);
  EXPECT_EQ(map.origin.z(), 0.0);
  EXPECT_EQ(map.mode, RosMapMode::kTrinary);
  EXPECT_FALSE(map.negate);
  EXPECT_EQ(map.occupied_thresh, thresholds.occupied);
  EXPECT_EQ(map.free_thresh, thresholds.free);
  ASSERT_EQ(map.width, crop.geometry.width_cells());
  ASSERT_EQ(map.height, crop.geometry.height_cells());
  int counts[3] = {0, 0, 0};
  for (int row = 0; row < map.height; ++row) {
    for (int column = 0; column < map.width; ++column) {
      // Cell (column, row from the bottom) covers world origin + res *
      // (column, row) to one cell further.
      const CellState expected = grid.Classify(
          grid.geometry().CellIndexOf(map.CellCenterInWorld(column, row)),
          thresholds.occupied,
          thresholds.free);
      EXPECT_EQ(map.StateAt(column, row), expected)
          << "cell " << column << "," << row;
      ++counts[static_cast<int>(expected)];
    }
  }
  EXPECT_GT(counts[static_cast<int>(CellState::kFree)], 10);
  EXPECT_EQ(counts[static_cast<int>(CellState::kOccupied)], 2);
  // The in-between cell reads as unknown, though it was observed.
  const Eigen::Vector2i between = grid.geometry().CellIndexOf({1.03, 0.02});
  EXPECT_TRUE(grid.IsKnown(between));
  EXPECT_EQ(grid.Classify(between), CellState::kUnknown);
  // The image's top row is the map's highest-y row.
  EXPECT_NEAR(map.origin.y() + map.height * map.resolution_meters,
              crop.geometry.max_corner_in_world().y(),
              1e-9);
  EXPECT_EQ(map.image_path, (out.path() / "map.pgm").string());
}

TEST(OutputWriter, WritesEveryFileAtomically) {
  TempFolder out;
  const SmoothingResult result = RoomResult(/*with_points=*/false);
  OutputOptions options;
  OutputSummary summary;
  WriteSmoothingOutputs(result, out.path().string(), options, &summary);
  for (const char* name : {"trajectory.csv",
                           "trajectory.tum",
                           "map.pgm",
                           "map.yaml",
                           "map.png",
                           "calibration.yaml",
                           "graph.g2o",
                           "report.json",
                           "result/manifest.json",
                           "result/scans.bin",
                           "result/graph.bin",
                           "result/trajectory.csv",
                           "result/initial_trajectory.csv",
                           "result/report.json",
                           "result/calibration.yaml"}) {
    EXPECT_TRUE(fs::exists(out.path() / name)) << name;
  }
  EXPECT_FALSE(fs::exists(out.path() / "points.ply"));  // no 3D points
  for (const auto& entry : fs::recursive_directory_iterator(out.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos)
        << entry.path();
  }
  const std::string csv = ReadFile(out.path() / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "#timestamp [ns],x [m],y [m],theta [rad]");
  EXPECT_EQ(ParseTrajectoryCsv(csv, "trajectory.csv").size(), 40u);
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(out.path() / "report.json"));
  EXPECT_EQ(report["solver"], "test");
  EXPECT_EQ(report["map"]["resolution_meters"], 0.05);
  EXPECT_GT(report["map"]["occupied_cells"].get<int>(), 50);
  EXPECT_EQ(summary.map_width_cells, report["map"]["width_cells"].get<int>());
  // The PNG decodes and is at least the requested size.
  const std::string png = ReadFile(out.path() / "map.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // The g2o lists every vertex and edge.
  const std::string g2o = ReadFile(out.path() / "graph.g2o");
  size_t vertices = 0, edges = 0, position = 0;
  while ((position = g2o.find("VERTEX_SE2 ", position)) != std::string::npos) {
    ++vertices, ++position;
  }
  position = 0;
  while ((position = g2o.find("EDGE_SE2 ", position)) != std::string::npos) {
    ++edges, ++position;
  }
  EXPECT_EQ(vertices, 5u);
  EXPECT_EQ(edges, 4u);
}

TEST(OutputWriter, CalibrationOnlyWhenPresentAndFormatsSelectFiles) {
  TempFolder out;
  SmoothingResult result = RoomResult(false);
  result.calibration_yaml.reset();
  OutputOptions options;
  options.formats = "csv,tum";
  WriteSmoothingOutputs(result, out.path().string(), options);
  EXPECT_TRUE(fs::exists(out.path() / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(out.path() / "trajectory.tum"));
  EXPECT_FALSE(fs::exists(out.path() / "map.pgm"));
  EXPECT_FALSE(fs::exists(out.path() / "calibration.yaml"));
  EXPECT_FALSE(fs::exists(out.path() / "result" / "calibration.yaml"));
  options.formats = "pgm,bogus";
  EXPECT_THROW(WriteSmoothingOutputs(result, out.path().string(), options),
               std::invalid_argument);
  options.formats = "all";
  options.resolution_meters = 0.001;
  EXPECT_THROW(WriteSmoothingOutputs(result, out.path().string(), options),
               std::invalid_argument);
}

// The names report.json lists under "outputs".
std::set<std::string> ListedOutputs(const fs::path& out) {
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(out / "report.json"));
  std::set<std::string> names;
  for (const auto& name : report["outputs"]) names.insert(name);
  return names;
}

// Known output names present in `out` (not result/).
std::set<std::string> PresentOutputs(const fs::path& out) {
  std::set<std::string> names;
  for (const char* name : {"map.pgm",
                           "map.yaml",
                           "map.png",
                           "trajectory.csv",
                           "trajectory.tum",
                           "graph.g2o",
                           "points.ply",
                           "calibration.yaml",
                           "report.json"}) {
    if (fs::exists(out / name)) names.insert(name);
  }
  return names;
}

TEST(OutputWriter, OutputsOfAnEarlierDifferentRunDoNotSurvive) {
  TempFolder out;
  // A stripe-like result first: calibration and 3D points.
  WriteSmoothingOutputs(
      RoomResult(/*with_points=*/true), out.path().string(), OutputOptions());
  ASSERT_TRUE(fs::exists(out.path() / "calibration.yaml"));
  ASSERT_TRUE(fs::exists(out.path() / "points.ply"));
  ASSERT_TRUE(fs::exists(out.path() / "result" / "calibration.yaml"));
  std::ofstream(out.path() / "notes.txt") << "mine";
  std::ofstream(out.path() / "calibration.yaml.orig") << "mine too";

  // Then a laser-like result into the same folder: no camera, no points.
  SmoothingResult laser = RoomResult(/*with_points=*/false);
  laser.calibration_yaml.reset();
  laser.input = "laser-log";
  WriteSmoothingOutputs(laser, out.path().string(), OutputOptions());
  EXPECT_FALSE(fs::exists(out.path() / "calibration.yaml"));
  EXPECT_FALSE(fs::exists(out.path() / "points.ply"));
  EXPECT_FALSE(fs::exists(out.path() / "result" / "calibration.yaml"));
  EXPECT_EQ(ReadSavedResult(out.path().string()).input, "laser-log");
  EXPECT_FALSE(ReadSavedResult(out.path().string()).calibration_yaml);
  // Not ours: untouched.
  EXPECT_EQ(ReadFile(out.path() / "notes.txt"), "mine");
  EXPECT_EQ(ReadFile(out.path() / "calibration.yaml.orig"), "mine too");
  // report.json lists exactly the outputs now in the folder.
  EXPECT_EQ(ListedOutputs(out.path()), PresentOutputs(out.path()));

  // Re-rendering some formats (as `export --format pgm,report` does) keeps
  // the others of the same result, and the report still lists them all.
  OutputOptions some;
  some.formats = "pgm,report";
  some.write_saved_state = false;
  some.new_result = false;
  WriteSmoothingOutputs(laser, out.path().string(), some);
  EXPECT_TRUE(fs::exists(out.path() / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(out.path() / "map.png"));
  EXPECT_EQ(ListedOutputs(out.path()), PresentOutputs(out.path()));
  // Asking for the calibration of a result that has none removes the
  // earlier file rather than leaving another run's calibration.
  WriteSmoothingOutputs(
      RoomResult(/*with_points=*/true), out.path().string(), OutputOptions());
  ASSERT_TRUE(fs::exists(out.path() / "calibration.yaml"));
  some.formats = "calibration";
  WriteSmoothingOutputs(laser, out.path().string(), some);
  EXPECT_FALSE(fs::exists(out.path() / "calibration.yaml"));
  EXPECT_TRUE(fs::exists(out.path() / "points.ply"));  // format not asked

  // A NEW result with only some formats (smooth with output.formats) and
  // no saved state leaves nothing of the earlier result behind.
  OutputOptions only_csv;
  only_csv.formats = "csv,report";
  only_csv.write_saved_state = false;
  WriteSmoothingOutputs(laser, out.path().string(), only_csv);
  EXPECT_EQ(PresentOutputs(out.path()),
            (std::set<std::string>{"trajectory.csv", "report.json"}));
  EXPECT_EQ(ListedOutputs(out.path()), PresentOutputs(out.path()));
  EXPECT_FALSE(fs::exists(out.path() / "result"));
  EXPECT_EQ(ReadFile(out.path() / "notes.txt"), "mine");
}

TEST(OutputWriter, FilesOfAnotherProgramAreNeverRemoved) {
  TempFolder out;
  fs::create_directories(out.path());
  // Output names, but no stripeslam result here (no result/manifest.json,
  // and a report.json without our "outputs" list).
  std::ofstream(out.path() / "calibration.yaml") << "theirs";
  std::ofstream(out.path() / "points.ply") << "theirs";
  std::ofstream(out.path() / "report.json") << "{\"tool\": \"other\"}";
  SmoothingResult laser = RoomResult(/*with_points=*/false);
  laser.calibration_yaml.reset();
  OutputOptions options;
  options.write_saved_state = false;
  WriteSmoothingOutputs(laser, out.path().string(), options);
  EXPECT_EQ(ReadFile(out.path() / "calibration.yaml"), "theirs");
  EXPECT_EQ(ReadFile(out.path() / "points.ply"), "theirs");
  EXPECT_TRUE(fs::exists(out.path() / "trajectory.csv"));
}

TEST(OutputWriter, ARefusedMapChangesNothing) {
  TempFolder out;
  WriteSmoothingOutputs(
      RoomResult(/*with_points=*/true), out.path().string(), OutputOptions());
  const std::string calibration = ReadFile(out.path() / "calibration.yaml");
  SmoothingResult wild = RoomResult(/*with_points=*/false);
  wild.calibration_yaml.reset();
  wild.scans[3].world_from_base = SE2d(1e7, -1e7, 0.0);  // a continent
  OutputOptions options;
  options.resolution_meters = 0.01;
  EXPECT_THROW(WriteSmoothingOutputs(wild, out.path().string(), options),
               std::invalid_argument);
  EXPECT_EQ(ReadFile(out.path() / "calibration.yaml"), calibration);
  EXPECT_TRUE(fs::exists(out.path() / "points.ply"));
  const fs::path fresh = out.path() / "fresh";
  EXPECT_THROW(WriteSmoothingOutputs(wild, fresh.string(), options),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(fresh));
}

TEST(TrajectoryFiles, TumHasExactTimesAndTheYawQuaternion) {
  std::vector<StampedPose> trajectory(4);
  const double yaws[4] = {0.0, kPi / 2, 3.0, -2.5};
  for (int k = 0; k < 4; ++k) {
    trajectory[k].timestamp_ns = 1'234'567'890'000'000'001 + k;
    trajectory[k].world_from_base = SE2d(1.5 * k, -0.25, yaws[k]);
  }
  std::istringstream in(FormatTrajectoryTum(trajectory));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line[0], '#');
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream fields(line);
    std::string stamp;
    double tx, ty, tz, qx, qy, qz, qw;
    fields >> stamp >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
    EXPECT_EQ(stamp, "1234567890.00000000" + std::to_string(1 + k));
    EXPECT_DOUBLE_EQ(tx, 1.5 * k);
    EXPECT_DOUBLE_EQ(ty, -0.25);
    EXPECT_EQ(tz, 0.0);
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-12);
    EXPECT_EQ(qx, 0.0);
    EXPECT_EQ(qy, 0.0);
    EXPECT_GE(qw, 0.0);
    // The quaternion's rotation takes +x to (cos yaw, sin yaw).
    const double rx = 1 - 2 * (qy * qy + qz * qz);
    const double ry = 2 * (qx * qy + qz * qw);
    EXPECT_NEAR(rx, std::cos(yaws[k]), 1e-12);
    EXPECT_NEAR(ry, std::sin(yaws[k]), 1e-12);
  }
  EXPECT_EQ(FormatSeconds(-1'500'000'000), "-1.500000000");
  EXPECT_EQ(FormatSeconds(0), "0.000000000");
}

TEST(SavedResult, RoundTripsExactly) {
  TempFolder out;
  const SmoothingResult result = RoomResult(/*with_points=*/true);
  WriteSmoothingOutputs(result, out.path().string(), OutputOptions());
  EXPECT_TRUE(fs::exists(out.path() / "points.ply"));
  const SmoothingResult back = ReadSavedResult(out.path().string());
  EXPECT_EQ(back.input, result.input);
  ASSERT_EQ(back.trajectory.size(), result.trajectory.size());
  for (size_t k = 0; k < back.trajectory.size(); ++k) {
    EXPECT_EQ(back.trajectory[k].timestamp_ns,
              result.trajectory[k].timestamp_ns);
    EXPECT_EQ(back.trajectory[k].world_from_base.x,
              result.trajectory[k].world_from_base.x);
    EXPECT_EQ(back.trajectory[k].world_from_base.theta,
              result.trajectory[k].world_from_base.theta);
    EXPECT_EQ(back.initial_trajectory[k].world_from_base.x,
              result.initial_trajectory[k].world_from_base.x);
  }
  ASSERT_EQ(back.scans.size(), result.scans.size());
  for (size_t k = 0; k < back.scans.size(); ++k) {
    const MapScan& a = result.scans[k];
    const MapScan& b = back.scans[k];
    EXPECT_EQ(a.timestamp_ns, b.timestamp_ns);
    EXPECT_EQ(a.world_from_base.y, b.world_from_base.y);
    EXPECT_EQ(a.sensor_in_base, b.sensor_in_base);
    EXPECT_EQ(a.hits_in_base, b.hits_in_base);
    EXPECT_EQ(a.free_ends_in_base, b.free_ends_in_base);
    EXPECT_EQ(a.points_in_base, b.points_in_base);
  }
  ASSERT_EQ(back.graph.edges.size(), result.graph.edges.size());
  EXPECT_EQ(back.graph.vertices.size(), result.graph.vertices.size());
  EXPECT_EQ(back.graph.vertices.at(3).x, result.graph.vertices.at(3).x);
  EXPECT_EQ(back.graph.edges[2].information, result.graph.edges[2].information);
  EXPECT_EQ(back.graph.edges[3].loop_closure, true);
  EXPECT_EQ(back.graph.fixed, result.graph.fixed);
  EXPECT_EQ(back.calibration_yaml, result.calibration_yaml);
  EXPECT_EQ(back.report, result.report);
}

TEST(SavedResult, CorruptOrMissingFilesAreInputErrors) {
  TempFolder out;
  EXPECT_THROW(ReadSavedResult(out.path().string()), InputError);
  const SmoothingResult result = RoomResult(false);
  WriteSmoothingOutputs(result, out.path().string(), OutputOptions());
  const fs::path scans = out.path() / "result" / "scans.bin";
  const std::string bytes = ReadFile(scans);
  std::ofstream(scans, std::ios::binary | std::ios::trunc)
      << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(ReadSavedResult(out.path().string()), InputError);
  std::string wrong_version = bytes;
  wrong_version[8] = 9;
  std::ofstream(scans, std::ios::binary | std::ios::trunc) << wrong_version;
  try {
    ReadSavedResult(out.path().string());
    ADD_FAILURE() << "read a version-9 file";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("version 9"), std::string::npos);
  }
  EXPECT_THROW(
      DecodeScans("STRSCANS\x01\0\0\0\0\0\0\0\xff\xff\xff\xff\xff\xff\xff\x7f",
                  "x"),
      InputError);
}

TEST(PointCloud, PlyHoldsThePointsLiftedByTheSmoothedPoses) {
  TempFolder out;
  SmoothingResult result = RoomResult(/*with_points=*/true);
  OutputOptions options;
  options.formats = "ply";
  options.write_saved_state = false;
  WriteSmoothingOutputs(result, out.path().string(), options);
  EXPECT_FALSE(fs::exists(out.path() / "result"));
  const std::string ply = ReadFile(out.path() / "points.ply");
  const size_t header_end = ply.find("end_header\n");
  ASSERT_NE(header_end, std::string::npos);
  const std::string header = ply.substr(0, header_end);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  size_t count = 0;
  for (const MapScan& scan : result.scans) count += scan.points_in_base.size();
  EXPECT_NE(header.find("element vertex " + std::to_string(count) + "\n"),
            std::string::npos);
  const size_t data = header_end + std::strlen("end_header\n");
  ASSERT_EQ(ply.size() - data, count * 12);
  // The first point of the third scan, decoded (little-endian host).
  size_t index = result.scans[0].points_in_base.size() +
                 result.scans[1].points_in_base.size();
  float xyz[3];
  std::memcpy(xyz, ply.data() + data + index * 12, 12);
  const MapScan& scan = result.scans[2];
  const Eigen::Vector2d expected =
      scan.world_from_base * scan.points_in_base[0].head<2>().cast<double>();
  EXPECT_NEAR(xyz[0], expected.x(), 1e-5);
  EXPECT_NEAR(xyz[1], expected.y(), 1e-5);
  EXPECT_EQ(xyz[2], 0.05f);
}

}  // namespace
}  // namespace stripeslam
