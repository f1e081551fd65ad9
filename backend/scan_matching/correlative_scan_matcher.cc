#include "backend/scan_matching/correlative_scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace stripeslam {
namespace {

struct Candidate {
  int angle_index = 0;
  int dx = 0, dy = 0;  // offset in cells
  double score = 0.0;
};

struct DiscreteScan {
  double theta = 0.0;
  std::vector<Eigen::Vector2i> cells;
};

double ScoreAtLevel(const LikelihoodGrid& grid,
                    int level,
                    const DiscreteScan& scan,
                    const std::vector<double>& weights,
                    double total_weight,
                    int dx,
                    int dy) {
  double sum = 0.0;
  for (size_t i = 0; i < scan.cells.size(); ++i) {
    sum +=
        weights[i] * grid.PyramidValue(
                         level, scan.cells[i].x() + dx, scan.cells[i].y() + dy);
  }
  return sum / total_weight;
}

}  // namespace

double ScoreScan(const LikelihoodGrid& grid,
                 const WeightedPoints2D& points_in_scan,
                 const SE2d& map_from_scan) {
  double sum = 0.0, total = 0.0;
  for (const WeightedPoint2D& p : points_in_scan) {
    const Eigen::Vector2d cell = grid.ToCell(map_from_scan * p.point);
    sum += p.weight * grid.Value(static_cast<int>(std::lround(cell.x())),
                                 static_cast<int>(std::lround(cell.y())));
    total += p.weight;
  }
  return total > 0 ? sum / total : 0.0;
}

CorrelativeMatch CorrelativeMatchScan(const LikelihoodGrid& grid,
                                      const WeightedPoints2D& points_in_scan,
                                      const SE2d& initial_map_from_scan,
                                      const CorrelativeSearchOptions& options) {
  CorrelativeMatch best;
  if (grid.empty() || points_in_scan.empty()) return best;
  const double resolution = grid.resolution();

  double max_range = resolution;
  double total_weight = 0.0;
  std::vector<double> weights;
  weights.reserve(points_in_scan.size());
  for (const WeightedPoint2D& p : points_in_scan) {
    max_range = std::max(max_range, p.point.norm());
    weights.push_back(p.weight);
    total_weight += p.weight;
  }
  if (!(total_weight > 0)) return best;

  double angular_step = options.angular_step_radians;
  if (angular_step <= 0) {
    angular_step = std::acos(std::max(
        -1.0, 1.0 - resolution * resolution / (2 * max_range * max_range)));
  }
  angular_step = std::min(angular_step, options.max_angular_step_radians);
  const int num_angles_half = static_cast<int>(
      std::ceil(options.angular_window_radians / angular_step));
  const int window_cells =
      static_cast<int>(std::ceil(options.linear_window_meters / resolution));

  int depth = options.branch_and_bound_depth;
  if (depth <= 0) {
    depth = 1;
    while ((1 << (depth - 1)) < (2 * window_cells + 1) / 4 && depth < 7) {
      ++depth;
    }
  }
  grid.EnsurePyramid(depth);
  const int top = depth - 1;

  // One discretised copy of the scan per rotation.
  std::vector<DiscreteScan> scans;
  scans.reserve(static_cast<size_t>(2 * num_angles_half + 1));
  const Eigen::Vector2d t0 = initial_map_from_scan.translation();
  for (int a = -num_angles_half; a <= num_angles_half; ++a) {
    DiscreteScan scan;
    scan.theta = initial_map_from_scan.theta + a * angular_step;
    const SE2d pose(t0.x(), t0.y(), scan.theta);
    scan.cells.reserve(points_in_scan.size());
    for (const WeightedPoint2D& p : points_in_scan) {
      const Eigen::Vector2d cell = grid.ToCell(pose * p.point);
      scan.cells.emplace_back(static_cast<int>(std::lround(cell.x())),
                              static_cast<int>(std::lround(cell.y())));
    }
    scans.push_back(std::move(scan));
  }

  // Top-level candidates, best first.
  const int top_step = 1 << top;
  std::vector<Candidate> candidates;
  for (int a = 0; a < static_cast<int>(scans.size()); ++a) {
    for (int dx = -window_cells; dx <= window_cells; dx += top_step) {
      for (int dy = -window_cells; dy <= window_cells; dy += top_step) {
        Candidate c{a, dx, dy, 0.0};
        c.score =
            ScoreAtLevel(grid, top, scans[a], weights, total_weight, dx, dy);
        candidates.push_back(c);
      }
    }
  }
  const auto by_score = [](const Candidate& a, const Candidate& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.angle_index != b.angle_index) return a.angle_index < b.angle_index;
    if (a.dx != b.dx) return a.dx < b.dx;
    return a.dy < b.dy;
  };
  std::sort(candidates.begin(), candidates.end(), by_score);

  double best_score = options.min_score;
  Candidate best_candidate;
  bool found = false;
  // Depth-first branch and bound; a level's score bounds its children's.
  struct Frame {
    std::vector<Candidate> children;
    size_t next = 0;
    int level = 0;
  };
  std::vector<Frame> stack;
  stack.push_back(Frame{std::move(candidates), 0, top});
  while (!stack.empty()) {
    Frame& frame = stack.back();
    if (frame.next >= frame.children.size()) {
      stack.pop_back();
      continue;
    }
    const Candidate c = frame.children[frame.next++];
    if (c.score <= best_score) {
      // Sorted: the rest of this frame scores no better.
      frame.next = frame.children.size();
      continue;
    }
    if (frame.level == 0) {
      // The bounds above hold for the penalised score too (penalty <= 1);
      // a leaf the penalty sinks does not prune its siblings.
      const double dx = c.dx * resolution, dy = c.dy * resolution;
      const double dtheta =
          scans[c.angle_index].theta - initial_map_from_scan.theta;
      const double score =
          c.score *
          std::exp(-(options.translation_penalty_per_m2 * (dx * dx + dy * dy) +
                     options.rotation_penalty_per_rad2 * dtheta * dtheta));
      if (score > best_score) {
        best_score = score;
        best_candidate = c;
        found = true;
      }
      continue;
    }
    const int level = frame.level - 1;
    const int half = 1 << level;
    std::vector<Candidate> children;
    for (int ox : {0, half}) {
      for (int oy : {0, half}) {
        Candidate child{c.angle_index, c.dx + ox, c.dy + oy, 0.0};
        if (child.dx > window_cells || child.dy > window_cells) continue;
        child.score = ScoreAtLevel(grid,
                                   level,
                                   scans[c.angle_index],
                                   weights,
                                   total_weight,
                                   child.dx,
                                   child.dy);
        children.push_back(child);
      }
    }
    std::sort(children.begin(), children.end(), by_score);
    stack.push_back(Frame{std::move(children), 0, level});
  }
  if (!found) return best;
  best.found = true;
  best.score = best_score;
  best.map_from_scan =
      SE2d(t0.x() + best_candidate.dx * resolution,
           t0.y() + best_candidate.dy * resolution,
           NormalizeAngle(scans[best_candidate.angle_index].theta));
  return best;
}

}  // namespace stripeslam
