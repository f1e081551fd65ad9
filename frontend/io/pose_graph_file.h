#pragma once

#include "frontend/geometry/se2.h"

#include <Eigen/Core>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace stripeslam {

// A 2D pose graph as read from a g2o or TORO file.
struct PoseGraphEdge {
  int from = 0;      // i
  int to = 0;        // j
  SE2d measurement;  // pose of j in the frame of i
  // Full information matrix, rows/columns ordered (x, y, theta).
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  // Whether the edge may be a false association (a loop closure) and so
  // gets the robust treatment. Files don't say: the reader marks every edge
  // whose ids are not consecutive (|i - j| != 1).
  bool loop_closure = false;
  int line = 0;  // where it was read (0 if made in memory)
};

struct PoseGraph2D {
  std::map<int, SE2d> vertices;  // id -> pose in world (initial guess)
  std::vector<PoseGraphEdge> edges;
  std::set<int> fixed;  // ids held constant (FIX lines)

  // Ids of every vertex named by an edge or a VERTEX line, sorted.
  std::vector<int> AllIds() const;
};

struct PoseGraphReadStats {
  int vertex_lines = 0;
  int edge_lines = 0;
  int skipped_lines = 0;  // unknown tags (landmarks, 3D, comments)
  std::string format;     // "g2o", "toro", "mixed" or "isam"
};

enum class PoseGraphFileFormat {
  kAuto,       // iSAM if any ODOMETRY or LANDMARK line, else g2o/TORO
  kG2oOrToro,  // VERTEX_SE2/EDGE_SE2/FIX and VERTEX2/EDGE2 (information)
  kIsam,       // ODOMETRY/EDGE2 with upper square-root information
};

// Reads g2o (VERTEX_SE2, EDGE_SE2, FIX) and TORO (VERTEX2, EDGE2; TORO's
// information order I11 I12 I22 I33 I13 I23) lines; other tags are skipped
// and counted. Throws InputError (file, line) for malformed known lines,
// non-finite numbers, or a non-symmetric-positive-definite information.
// iSAM files (`ODOMETRY|EDGE2 i j dx dy dth s11 s12 s13 s22 s23 s33`, s the
// upper-triangular square root of the information, row-first) are read with
// format kIsam; kAuto picks it when the file has ODOMETRY/LANDMARK lines
// (an iSAM file of EDGE2 lines only needs kIsam explicitly).
PoseGraph2D ReadPoseGraphFile(
    const std::string& path,
    PoseGraphReadStats* stats = nullptr,
    PoseGraphFileFormat format = PoseGraphFileFormat::kAuto);

// The g2o text of a graph: VERTEX_SE2, FIX, EDGE_SE2 lines, %.17g.
std::string FormatG2o(const PoseGraph2D& graph);

// Writes VERTEX_SE2 / EDGE_SE2 (and FIX) lines, atomically.
void WriteG2oFile(const PoseGraph2D& graph, const std::string& path);

}  // namespace stripeslam
