#pragma once

#include "backend/output/smoothing_result.h"

#include <string>
#include <vector>

namespace stripeslam {

// The folder `smooth` keeps beside its outputs, OUT/result/, from which
// `stripeslam export` re-renders every file without solving again
// (docs/formats.md):
//   manifest.json            format "stripeslam-result/1", input, counts
//   trajectory.csv           the smoothed poses (exact decimals)
//   initial_trajectory.csv   the poses before smoothing
//   scans.bin                the MapScans, little-endian, versioned
//   graph.bin                the pose graph, little-endian, versioned
//   report.json              SmoothingResult::report as given
//   calibration.yaml         only when the result has one
// Each file is written atomically.
// `render` (the map resolution and max range used) is kept in the manifest
// so `export` re-renders the same way unless told otherwise.
void WriteSavedResult(const SmoothingResult& result,
                      const std::string& out_dir,
                      const nlohmann::json& render = nlohmann::json::object());

// OUT/result/manifest.json, checked for the format; throws InputError.
nlohmann::json ReadSavedManifest(const std::string& out_dir);

// Reads OUT/result/ back. Throws InputError naming the file when it is
// missing, of another format version, or corrupt.
SmoothingResult ReadSavedResult(const std::string& out_dir);

// The binary blocks of the folder, exposed for tests.
std::string EncodeScans(const std::vector<MapScan>& scans);
std::vector<MapScan> DecodeScans(const std::string& bytes,
                                 const std::string& file);
std::string EncodePoseGraph(const PoseGraph2D& graph);
PoseGraph2D DecodePoseGraph(const std::string& bytes, const std::string& file);

// The whole file; throws InputError when it cannot be read.
std::string ReadWholeFile(const std::string& path);

}  // namespace stripeslam
