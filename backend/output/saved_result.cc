#include "backend/output/saved_result.h"

#include "backend/output/binary_io.h"
#include "backend/output/trajectory_files.h"
#include "frontend/io/atomic_file.h"
#include "frontend/io/input_error.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace stripeslam {
namespace {

constexpr char kManifestFormat[] = "stripeslam-result/1";
constexpr char kScansMagic[] = "STRSCANS";  // 8 bytes, no terminator
constexpr char kGraphMagic[] = "STRGRAPH";
constexpr uint32_t kScansVersion = 1;
constexpr uint32_t kGraphVersion = 1;

void PutHeader(ByteWriter* writer, const char* magic, uint32_t version) {
  writer->PutBytes(std::string(magic, 8));
  writer->Put<uint32_t>(version);
  writer->Put<uint32_t>(0);  // reserved
}

void CheckHeader(ByteReader* reader, const char* magic, uint32_t version) {
  if (reader->remaining() < 16 ||
      reader->GetBytes(8) != std::string(magic, 8)) {
    throw InputError(reader->file(),
                     0,
                     std::string("not a stripeslam ") + magic +
                         " file; re-run `stripeslam smooth`");
  }
  const uint32_t found = reader->Get<uint32_t>();
  reader->Get<uint32_t>();
  if (found != version) {
    throw InputError(reader->file(),
                     0,
                     "format version " + std::to_string(found) +
                         ", this stripeslam reads version " +
                         std::to_string(version) +
                         "; re-run `stripeslam smooth` with this version");
  }
}

// A count read from the file, checked against the bytes left so a corrupt
// count cannot ask for gigabytes.
uint64_t GetCount(ByteReader* reader, size_t bytes_per_item) {
  const uint64_t count = reader->Get<uint64_t>();
  if (bytes_per_item > 0 && count > reader->remaining() / bytes_per_item) {
    reader->Require(reader->remaining() + 1);  // throws "truncated"
  }
  return count;
}

}  // namespace

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path,
                     0,
                     "cannot read the file; is this the --out folder of a "
                     "finished `stripeslam smooth`?");
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

std::string EncodeScans(const std::vector<MapScan>& scans) {
  ByteWriter writer;
  size_t floats = 0;
  for (const MapScan& scan : scans) {
    floats += 2 * (scan.hits_in_base.size() + scan.free_ends_in_base.size()) +
              3 * scan.points_in_base.size();
  }
  writer.Reserve(24 + scans.size() * 64 + floats * 4);
  PutHeader(&writer, kScansMagic, kScansVersion);
  writer.Put<uint64_t>(scans.size());
  for (const MapScan& scan : scans) {
    writer.Put<int64_t>(scan.timestamp_ns);
    writer.Put(scan.world_from_base.x);
    writer.Put(scan.world_from_base.y);
    writer.Put(scan.world_from_base.theta);
    writer.Put(scan.sensor_in_base.x());
    writer.Put(scan.sensor_in_base.y());
    writer.Put<uint32_t>(static_cast<uint32_t>(scan.hits_in_base.size()));
    writer.Put<uint32_t>(static_cast<uint32_t>(scan.free_ends_in_base.size()));
    writer.Put<uint32_t>(static_cast<uint32_t>(scan.points_in_base.size()));
    writer.Put<uint32_t>(0);  // reserved
    for (const Eigen::Vector2f& p : scan.hits_in_base) {
      writer.Put(p.x());
      writer.Put(p.y());
    }
    for (const Eigen::Vector2f& p : scan.free_ends_in_base) {
      writer.Put(p.x());
      writer.Put(p.y());
    }
    for (const Eigen::Vector3f& p : scan.points_in_base) {
      writer.Put(p.x());
      writer.Put(p.y());
      writer.Put(p.z());
    }
  }
  return writer.bytes();
}

std::vector<MapScan> DecodeScans(const std::string& bytes,
                                 const std::string& file) {
  ByteReader reader(bytes, file);
  CheckHeader(&reader, kScansMagic, kScansVersion);
  constexpr size_t kScanHeaderBytes = 8 + 5 * 8 + 4 * 4;
  const uint64_t count = GetCount(&reader, kScanHeaderBytes);
  std::vector<MapScan> scans(count);
  for (MapScan& scan : scans) {
    scan.timestamp_ns = reader.Get<int64_t>();
    scan.world_from_base.x = reader.Get<double>();
    scan.world_from_base.y = reader.Get<double>();
    scan.world_from_base.theta = reader.Get<double>();
    scan.sensor_in_base.x() = reader.Get<double>();
    scan.sensor_in_base.y() = reader.Get<double>();
    const uint64_t hits = reader.Get<uint32_t>();
    const uint64_t free_ends = reader.Get<uint32_t>();
    const uint64_t points = reader.Get<uint32_t>();
    reader.Get<uint32_t>();
    reader.Require(4 * (2 * (hits + free_ends) + 3 * points));
    scan.hits_in_base.resize(hits);
    for (Eigen::Vector2f& p : scan.hits_in_base) {
      p.x() = reader.Get<float>();
      p.y() = reader.Get<float>();
    }
    scan.free_ends_in_base.resize(free_ends);
    for (Eigen::Vector2f& p : scan.free_ends_in_base) {
      p.x() = reader.Get<float>();
      p.y() = reader.Get<float>();
    }
    scan.points_in_base.resize(points);
    for (Eigen::Vector3f& p : scan.points_in_base) {
      p.x() = reader.Get<float>();
      p.y() = reader.Get<float>();
      p.z() = reader.Get<float>();
    }
  }
  if (!reader.AtEnd()) {
    throw InputError(file,
                     0,
                     "unexpected bytes after the last scan; the file "
                     "is corrupt, re-run `stripeslam smooth`");
  }
  return scans;
}

std::string EncodePoseGraph(const PoseGraph2D& graph) {
  ByteWriter writer;
  PutHeader(&writer, kGraphMagic, kGraphVersion);
  writer.Put<uint64_t>(graph.vertices.size());
  for (const auto& [id, pose] : graph.vertices) {
    writer.Put<int32_t>(id);
    writer.Put(pose.x);
    writer.Put(pose.y);
    writer.Put(pose.theta);
  }
  writer.Put<uint64_t>(graph.edges.size());
  for (const PoseGraphEdge& edge : graph.edges) {
    writer.Put<int32_t>(edge.from);
    writer.Put<int32_t>(edge.to);
    writer.Put(edge.measurement.x);
    writer.Put(edge.measurement.y);
    writer.Put(edge.measurement.theta);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) writer.Put(edge.information(r, c));
    }
    writer.Put<uint8_t>(edge.loop_closure ? 1 : 0);
    writer.Put<int32_t>(edge.line);
  }
  writer.Put<uint64_t>(graph.fixed.size());
  for (int id : graph.fixed) writer.Put<int32_t>(id);
  return writer.bytes();
}

PoseGraph2D DecodePoseGraph(const std::string& bytes, const std::string& file) {
  ByteReader reader(bytes, file);
  CheckHeader(&reader, kGraphMagic, kGraphVersion);
  PoseGraph2D graph;
  const uint64_t vertices = GetCount(&reader, 4 + 3 * 8);
  for (uint64_t k = 0; k < vertices; ++k) {
    const int id = reader.Get<int32_t>();
    SE2d pose;
    pose.x = reader.Get<double>();
    pose.y = reader.Get<double>();
    pose.theta = reader.Get<double>();
    graph.vertices[id] = pose;
  }
  const uint64_t edges = GetCount(&reader, 2 * 4 + 12 * 8 + 1 + 4);
  graph.edges.resize(edges);
  for (PoseGraphEdge& edge : graph.edges) {
    edge.from = reader.Get<int32_t>();
    edge.to = reader.Get<int32_t>();
    edge.measurement.x = reader.Get<double>();
    edge.measurement.y = reader.Get<double>();
    edge.measurement.theta = reader.Get<double>();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) edge.information(r, c) = reader.Get<double>();
    }
    edge.loop_closure = reader.Get<uint8_t>() != 0;
    edge.line = reader.Get<int32_t>();
  }
  const uint64_t fixed = GetCount(&reader, 4);
  for (uint64_t k = 0; k < fixed; ++k)
    graph.fixed.insert(reader.Get<int32_t>());
  if (!reader.AtEnd()) {
    throw InputError(file,
                     0,
                     "unexpected bytes after the graph; the file is "
                     "corrupt, re-run `stripeslam smooth`");
  }
  return graph;
}

void WriteSavedResult(const SmoothingResult& result,
                      const std::string& out_dir,
                      const nlohmann::json& render) {
  const std::filesystem::path folder =
      std::filesystem::path(out_dir) / "result";
  MakeDirectories(folder.string());
  auto path = [&](const char* name) { return (folder / name).string(); };
  // Until the new manifest lands, the folder must not pass for a result:
  // an interrupted rewrite would mix two runs.
  std::error_code ignored;
  std::filesystem::remove(path("manifest.json"), ignored);
  WriteFileAtomically(path("trajectory.csv"),
                      FormatTrajectoryCsv(result.trajectory));
  WriteFileAtomically(path("initial_trajectory.csv"),
                      FormatTrajectoryCsv(result.initial_trajectory));
  WriteFileAtomically(path("scans.bin"), EncodeScans(result.scans));
  WriteFileAtomically(path("graph.bin"), EncodePoseGraph(result.graph));
  WriteFileAtomically(path("report.json"), result.report.dump(2) + "\n");
  if (result.calibration_yaml) {
    WriteFileAtomically(path("calibration.yaml"), *result.calibration_yaml);
  } else {
    // A calibration left from an earlier run would be read back as ours.
    std::filesystem::remove(path("calibration.yaml"), ignored);
  }
  // The manifest last: a folder without it is not a finished result.
  nlohmann::json manifest;
  manifest["format"] = kManifestFormat;
  manifest["input"] = result.input;
  manifest["poses"] = result.trajectory.size();
  manifest["initial_poses"] = result.initial_trajectory.size();
  manifest["scans"] = result.scans.size();
  manifest["graph_vertices"] = result.graph.vertices.size();
  manifest["graph_edges"] = result.graph.edges.size();
  manifest["has_calibration"] = result.calibration_yaml.has_value();
  manifest["render"] = render;
  WriteFileAtomically(path("manifest.json"), manifest.dump(2) + "\n");
}

nlohmann::json ReadSavedManifest(const std::string& out_dir) {
  const std::filesystem::path folder =
      std::filesystem::path(out_dir) / "result";
  const std::string manifest_path = (folder / "manifest.json").string();
  if (!std::filesystem::exists(manifest_path)) {
    throw InputError(manifest_path,
                     0,
                     "no saved result here; give the --out folder of a "
                     "finished `stripeslam smooth`");
  }
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(ReadWholeFile(manifest_path));
  } catch (const nlohmann::json::exception& error) {
    throw InputError(manifest_path,
                     0,
                     std::string("not valid JSON (") + error.what() +
                         "); re-run `stripeslam smooth`");
  }
  if (!manifest.is_object() ||
      manifest.value("format", "") != kManifestFormat) {
    throw InputError(manifest_path,
                     0,
                     std::string("expected format \"") + kManifestFormat +
                         "\"; re-run `stripeslam smooth` with this version");
  }
  return manifest;
}

SmoothingResult ReadSavedResult(const std::string& out_dir) {
  const std::filesystem::path folder =
      std::filesystem::path(out_dir) / "result";
  auto path = [&](const char* name) { return (folder / name).string(); };
  const std::string manifest_path = path("manifest.json");
  const nlohmann::json manifest = ReadSavedManifest(out_dir);
  SmoothingResult result;
  result.input = manifest.value("input", "");
  result.trajectory = ParseTrajectoryCsv(ReadWholeFile(path("trajectory.csv")),
                                         path("trajectory.csv"));
  result.initial_trajectory =
      ParseTrajectoryCsv(ReadWholeFile(path("initial_trajectory.csv")),
                         path("initial_trajectory.csv"));
  result.scans =
      DecodeScans(ReadWholeFile(path("scans.bin")), path("scans.bin"));
  result.graph =
      DecodePoseGraph(ReadWholeFile(path("graph.bin")), path("graph.bin"));
  try {
    result.report = nlohmann::json::parse(ReadWholeFile(path("report.json")));
  } catch (const nlohmann::json::exception& error) {
    throw InputError(path("report.json"),
                     0,
                     std::string("not valid JSON (") + error.what() + ")");
  }
  if (manifest.value("has_calibration", false)) {
    result.calibration_yaml = ReadWholeFile(path("calibration.yaml"));
  }
  if (result.trajectory.size() != manifest.value("poses", size_t{0}) ||
      result.scans.size() != manifest.value("scans", size_t{0})) {
    throw InputError(manifest_path,
                     0,
                     "the counts do not match the files (an interrupted "
                     "write?); re-run `stripeslam smooth`");
  }
  return result;
}

}  // namespace stripeslam
