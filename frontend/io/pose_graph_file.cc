#include "frontend/io/pose_graph_file.h"

#include "frontend/io/atomic_file.h"
#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace stripeslam {
namespace {

// How many numbers follow each known tag.
constexpr int kVertexFields = 4;  // id x y theta
constexpr int kEdgeFields = 11;   // i j dx dy dtheta + 6 matrix entries

std::vector<std::string> SplitWhitespace(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream stream(line);
  std::string token;
  while (stream >> token) tokens.push_back(token);
  return tokens;
}

class LineParser {
 public:
  LineParser(const std::string& path,
             int line,
             const std::vector<std::string>& tokens)
      : path_(path), line_(line), tokens_(tokens) {}

  void ExpectFieldCount(int count, const std::string& syntax) const {
    if (static_cast<int>(tokens_.size()) != count + 1) {
      throw InputError(path_,
                       line_,
                       tokens_[0] + " needs " + std::to_string(count) +
                           " fields (" + syntax + "), found " +
                           std::to_string(tokens_.size() - 1));
    }
  }

  int Id(int index) const {
    int64_t value = 0;
    if (!ParseInt64(tokens_[index], &value) || value < 0 ||
        value > std::numeric_limits<int>::max()) {
      throw InputError(path_,
                       line_,
                       "field " + std::to_string(index) + " of " + tokens_[0] +
                           " must be a non-negative integer id, got '" +
                           tokens_[index] + "'");
    }
    return static_cast<int>(value);
  }

  double Number(int index) const {
    double value = 0;
    if (!ParseFiniteDouble(tokens_[index], &value)) {
      throw InputError(path_,
                       line_,
                       "field " + std::to_string(index) + " of " + tokens_[0] +
                           " must be a finite number, got '" + tokens_[index] +
                           "'");
    }
    return value;
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_, line_, what);
  }

 private:
  const std::string& path_;
  int line_;
  const std::vector<std::string>& tokens_;
};

// Symmetric positive definite, and not so close to singular that its
// Cholesky factor loses all precision.
bool IsSymmetricPositiveDefinite(const Eigen::Matrix3d& information) {
  if (!information.isApprox(information.transpose(), 1e-12)) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(information);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::Vector3d values = eigen.eigenvalues();
  return values.minCoeff() > 0.0 &&
         values.minCoeff() > 1e-14 * values.maxCoeff();
}

// Fills a symmetric matrix from its upper triangle, row-major
// (a11 a12 a13 a22 a23 a33).
Eigen::Matrix3d SymmetricFromUpper(const double* upper) {
  Eigen::Matrix3d m;
  m << upper[0], upper[1], upper[2],  //
      upper[1], upper[3], upper[4],   //
      upper[2], upper[4], upper[5];
  return m;
}

enum class EdgeLayout { kG2o, kToro, kIsam };

PoseGraphFileFormat DetectFormat(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  while (std::getline(in, text)) {
    const auto tokens = SplitWhitespace(text);
    if (tokens.empty()) continue;
    if (tokens[0] == "ODOMETRY" || tokens[0] == "LANDMARK") {
      return PoseGraphFileFormat::kIsam;
    }
  }
  return PoseGraphFileFormat::kG2oOrToro;
}

}  // namespace

std::vector<int> PoseGraph2D::AllIds() const {
  std::set<int> ids;
  for (const auto& [id, pose] : vertices) ids.insert(id);
  for (const auto& edge : edges) {
    ids.insert(edge.from);
    ids.insert(edge.to);
  }
  return std::vector<int>(ids.begin(), ids.end());
}

PoseGraph2D ReadPoseGraphFile(const std::string& path,
                              PoseGraphReadStats* stats,
                              PoseGraphFileFormat format) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(
        path, 0, "cannot open the pose graph file; check the path");
  }
  if (format == PoseGraphFileFormat::kAuto) format = DetectFormat(path);
  const bool isam = format == PoseGraphFileFormat::kIsam;

  PoseGraph2D graph;
  PoseGraphReadStats local_stats;
  bool saw_g2o = false, saw_toro = false;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::vector<std::string> tokens = SplitWhitespace(text);
    if (tokens.empty()) continue;
    const std::string& tag = tokens[0];
    const LineParser parse(path, line, tokens);

    const bool g2o_vertex = tag == "VERTEX_SE2";
    const bool toro_vertex = tag == "VERTEX2";
    if (g2o_vertex || toro_vertex) {
      parse.ExpectFieldCount(kVertexFields, "id x y theta");
      const int id = parse.Id(1);
      const SE2d pose(parse.Number(2), parse.Number(3), parse.Number(4));
      if (!graph.vertices.emplace(id, pose).second) {
        parse.Fail("vertex " + std::to_string(id) +
                   " is defined twice; keep one line");
      }
      ++local_stats.vertex_lines;
      (g2o_vertex ? saw_g2o : saw_toro) = true;
      continue;
    }

    EdgeLayout layout;
    if (tag == "EDGE_SE2") {
      layout = EdgeLayout::kG2o;
      saw_g2o = true;
    } else if (tag == "EDGE2" && !isam) {
      layout = EdgeLayout::kToro;
      saw_toro = true;
    } else if ((tag == "EDGE2" || tag == "ODOMETRY") && isam) {
      layout = EdgeLayout::kIsam;
    } else if (tag == "FIX") {
      if (tokens.size() < 2) parse.Fail("FIX needs at least one vertex id");
      for (size_t k = 1; k < tokens.size(); ++k) {
        graph.fixed.insert(parse.Id(static_cast<int>(k)));
      }
      saw_g2o = true;
      continue;
    } else {
      ++local_stats.skipped_lines;
      continue;
    }

    const char* syntax =
        layout == EdgeLayout::kG2o
            ? "i j dx dy dtheta I11 I12 I13 I22 I23 I33"
            : (layout == EdgeLayout::kToro
                   ? "i j dx dy dtheta I11 I12 I22 I33 I13 I23"
                   : "i j dx dy dtheta s11 s12 s13 s22 s23 s33");
    parse.ExpectFieldCount(kEdgeFields, syntax);
    PoseGraphEdge edge;
    edge.from = parse.Id(1);
    edge.to = parse.Id(2);
    if (edge.from == edge.to) {
      parse.Fail("edge joins vertex " + std::to_string(edge.from) +
                 " to itself; remove the line");
    }
    edge.measurement = SE2d(parse.Number(3), parse.Number(4), parse.Number(5));
    double m[6];
    for (int k = 0; k < 6; ++k) m[k] = parse.Number(6 + k);
    switch (layout) {
      case EdgeLayout::kG2o:
        edge.information = SymmetricFromUpper(m);
        break;
      case EdgeLayout::kToro: {
        // TORO order: I11 I12 I22 I33 I13 I23.
        const double upper[6] = {m[0], m[1], m[4], m[2], m[5], m[3]};
        edge.information = SymmetricFromUpper(upper);
        break;
      }
      case EdgeLayout::kIsam: {
        // Upper-triangular square-root information R: information = R^T R.
        Eigen::Matrix3d r;
        r << m[0], m[1], m[2], 0.0, m[3], m[4], 0.0, 0.0, m[5];
        edge.information = r.transpose() * r;
        break;
      }
    }
    if (!IsSymmetricPositiveDefinite(edge.information)) {
      parse.Fail(std::string("the information matrix is not positive "
                             "definite (expected ") +
                 syntax + ")" +
                 (layout == EdgeLayout::kToro
                      ? "; if this is an iSAM file (square-root "
                        "information), read it as format isam"
                      : ""));
    }
    edge.loop_closure = std::abs(static_cast<int64_t>(edge.from) -
                                 static_cast<int64_t>(edge.to)) != 1;
    edge.line = line;
    graph.edges.push_back(edge);
    ++local_stats.edge_lines;
  }
  const std::vector<int> ids = graph.AllIds();
  for (int id : graph.fixed) {
    if (!std::binary_search(ids.begin(), ids.end(), id)) {
      throw InputError(path,
                       0,
                       "FIX names vertex " + std::to_string(id) +
                           ", which no vertex or edge line mentions");
    }
  }
  local_stats.format =
      isam ? "isam"
           : (saw_g2o && saw_toro ? "mixed" : (saw_toro ? "toro" : "g2o"));
  if (stats != nullptr) *stats = local_stats;
  return graph;
}

std::string FormatG2o(const PoseGraph2D& graph) {
  std::string out;
  char buffer[512];
  for (const auto& [id, pose] : graph.vertices) {
    std::snprintf(buffer,
                  sizeof(buffer),
                  "VERTEX_SE2 %d %.17g %.17g %.17g\n",
                  id,
                  pose.x,
                  pose.y,
                  pose.theta);
    out += buffer;
  }
  for (int id : graph.fixed) {
    std::snprintf(buffer, sizeof(buffer), "FIX %d\n", id);
    out += buffer;
  }
  for (const PoseGraphEdge& edge : graph.edges) {
    const Eigen::Matrix3d& i = edge.information;
    std::snprintf(buffer,
                  sizeof(buffer),
                  "EDGE_SE2 %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g "
                  "%.17g %.17g\n",
                  edge.from,
                  edge.to,
                  edge.measurement.x,
                  edge.measurement.y,
                  edge.measurement.theta,
                  i(0, 0),
                  i(0, 1),
                  i(0, 2),
                  i(1, 1),
                  i(1, 2),
                  i(2, 2));
    out += buffer;
  }
  return out;
}

void WriteG2oFile(const PoseGraph2D& graph, const std::string& path) {
  WriteFileAtomically(path, FormatG2o(graph));
}

}  // namespace stripeslam
